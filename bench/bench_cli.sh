#!/usr/bin/env bash
# Whole-process time of `gearc --batch FILE` (median of 21 runs).
set -euo pipefail
exe=$1 params=$2
times=()
for i in $(seq 21); do
  s=$(date +%s%N); "$exe" --batch "$params" >/dev/null; e=$(date +%s%N)
  times+=($(( (e - s) / 1000 )))
done
med=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 11p)
echo "gearc --batch $params: median $(awk "BEGIN{print $med/1000}") ms whole process (21 runs)"
