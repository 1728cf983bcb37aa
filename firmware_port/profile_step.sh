#!/bin/sh
# profile_step.sh - instructions per RK4 step by function, from QEMU's exec
# log: the second, independent counting method beside size_report.sh's
# SysTick timing. QEMU runs the image with -singlestep (one instruction
# per translation block) and -d exec,nochain (one log line per executed
# block, tagged with the enclosing symbol), once in "bench 0" and once in
# "bench N" mode (with -icount shift=0, so that SysTick fires at the same
# instructions in both runs); the difference of the per-symbol counts divided by N is
# the cost of one gear_rk4_step (calibration and setup cancel out).
#
#   profile_step.sh [IMAGE] [N] [rk4|exact]
#       (default build/gear_fw_m4f_float.elf, 100, rk4: gear_rk4_step;
#        exact: gear_discrete_step_torques, i.e. one exact 1 ms tick, with
#        N held-torque ticks and N changing-torque ticks: per-tick figures
#        are then the mean of the two)
set -u
FW="$(cd "$(dirname "$0")" && pwd)"
IMG="${1:-$FW/build/gear_fw_m4f_float.elf}"
N="${2:-100}"
KIND="${3:-rk4}"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
case "$(basename "$IMG")" in *m3*) M=mps2-an385 ;; *) M=mps2-an386 ;; esac
for n in 0 "$N"; do
    timeout 600 qemu-system-arm -M "$M" -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -icount shift=0 -singlestep \
        -d exec,nochain -D "$T/exec_$n.log" -kernel "$IMG" -append "bench-$KIND $n" \
        </dev/null >/dev/null 2>&1 || { echo "profile_step.sh: qemu failed" >&2; exit 1; }
    awk '/^Trace/ {c[$NF]++} END {for (k in c) print k, c[k]}' "$T/exec_$n.log" |
        sort >"$T/prof_$n.txt"
done
echo "instructions per $KIND step by function ($(basename "$IMG"), $N steps):"
div="$N"; [ "$KIND" = exact ] && div=$((2 * N))
join -a1 -e0 -o 0,1.2,2.2 "$T/prof_$N.txt" "$T/prof_0.txt" |
    awk -v n="$div" '{d = ($2 - $3) / n; if (d >= 0.5) {printf "  %8.1f  %s\n", d, $1; s += d}}
                   END {printf "  %8.1f  TOTAL\n", s}' | sort -rn
