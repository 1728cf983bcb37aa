#!/usr/bin/env bash
# Exit 0 if this host can create a vcan interface itself (then the CAN tests
# can run directly, without tests/hil/vm/run_in_vcan_vm.sh), else exit 1.
# Needs root (CAP_NET_ADMIN) and iproute2. Creates and removes a temporary
# interface; prints the reason with -v.
set -euo pipefail
verbose=0
[ "${1:-}" = -v ] && verbose=1
say() { if [ "$verbose" = 1 ]; then echo "have_vcan: $*" >&2; fi; }

command -v ip >/dev/null 2>&1 || { say "no ip (iproute2)"; exit 1; }
if command -v modprobe >/dev/null 2>&1; then modprobe -q vcan 2>/dev/null || true; fi
name=vcantest$$
name=${name:0:15} # IFNAMSIZ - 1
if ip link add dev "$name" type vcan 2>/dev/null; then
	ip link delete dev "$name" 2>/dev/null || true
	say "yes: vcan interfaces can be created here"
	exit 0
fi
say "no: 'ip link add type vcan' failed (kernel without CONFIG_CAN_VCAN, or not root)"
exit 1
