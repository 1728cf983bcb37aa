#!/usr/bin/env bash
# The CLI on every example under valgrind memcheck: zero errors, zero leaks.
set -euo pipefail
gearc=$(realpath "$1") src=$(realpath "$2")
command -v valgrind >/dev/null || { echo "valgrind missing (make test installs it)"; exit 1; }
n=0
for p in "$src"/examples/*.params "$src"/tests/data/*.params; do
  valgrind --quiet --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=all \
    "$gearc" --batch "$p" --t-end 0.002 --summary >/dev/null 2>vg.txt || {
      echo "valgrind: $p"; cat vg.txt; exit 1; }
  n=$((n + 1))
done
valgrind --quiet --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=all \
  "$gearc" --batch "$src/tests/bad_inputs/pwl_decreasing.params" >/dev/null 2>vg.txt && exit 1
grep -q "profile times decrease" vg.txt && ! grep -q "==[0-9]*==" vg.txt || { cat vg.txt; exit 1; }
rm -f vg.txt
echo "valgrind: $((n + 1)) runs, 0 errors, 0 leaks"
