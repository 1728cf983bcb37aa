#!/usr/bin/env bash
# Real SocketCAN: the lockstep HIL run over vcan0 against gearc --batch.
# Where this host can create a vcan, run here; otherwise (this machine's
# kernel has no CONFIG_CAN) boot a stock Debian kernel under QEMU with the
# host root shared read-only and run the same comparison inside it.
# Usage: test_vcan.sh SOURCE_DIR GEARC
set -euo pipefail
src=$(realpath "$1") gearc=$(realpath "$2")
py="$src/.venv/bin/python"
[ -x "$py" ] || { echo "SKIP: no .venv (make test creates it)"; exit 77; }
compare=("$py" "$src/tools/gear_hil.py" compare "$src/examples/table1.params"
         --can socketcan:vcan0 --gearc "$gearc" --ticks 50)
compare_rev=("$py" "$src/tools/gear_hil.py" compare "$src/tests/data/start_reverse.params"
             --can socketcan:vcan0 --gearc "$gearc" --ticks 30)
if "$src/tests/hil/vm/have_vcan.sh"; then
  echo "host has vcan: running without the VM"
  ip link show vcan0 >/dev/null 2>&1 || { ip link add dev vcan0 type vcan && ip link set up vcan0; }
  "${compare[@]}" && "${compare_rev[@]}"
else
  echo "host kernel has no SocketCAN: running inside a QEMU guest with vcan"
  "$src/tests/hil/vm/run_in_vcan_vm.sh" --timeout 600 --workdir "$src" -- \
    sh -c "$(printf '%q ' "${compare[@]}") && $(printf '%q ' "${compare_rev[@]}")"
fi
