#!/usr/bin/env bash
# Run a command inside a small QEMU VM whose (stock Debian) kernel has
# SocketCAN + vcan, with the host's root filesystem shared over 9p.
#
# Usage: run_in_vcan_vm.sh [--timeout SECS] [--workdir DIR] [--rw DIR]...
#                          [--no-overlay] -- CMD ARGS...
#
#   --timeout SECS  time limit for CMD inside the VM (default 300). The VM is
#                   killed from the host if it is still running SECS +
#                   GEARC_VM_BOOT_GRACE (default 120) seconds after start.
#   --workdir DIR   directory CMD runs in (default: the current directory)
#   --rw DIR        share host directory DIR read-WRITE at the same path in the
#                   guest (repeatable), e.g. a build directory for artefacts
#   --no-overlay    chroot straight into the read-only 9p root (only /tmp,
#                   /run, /dev/shm writable). Default: the read-only 9p root is
#                   the lower layer of an overlayfs over a tmpfs, so the whole
#                   tree looks writable in the guest and writes are discarded.
#
# The host filesystem itself is always exported read-only (except --rw dirs).
# Inside the guest vcan0 exists and is up; $GEARC_IN_VCAN_VM=1 is set; the
# caller's environment is passed through. CMD's stdin is /dev/null.
#
# Exit status: CMD's exit status; 124 if CMD hit --timeout; 125 if the VM
# could not be set up / booted or no result came back.
#
# Environment knobs:
#   GEARC_VM_CACHE       cache dir (default $HOME/.cache/gearc-vm): the kernel
#                        .deb, vmlinux, modules and the initramfs are kept here
#   GEARC_VM_MEM         guest RAM in MiB (default 1024)
#   GEARC_VM_BOOT_GRACE  extra seconds allowed for boot/shutdown (default 120)
#   GEARC_VM_VERBOSE=1   print progress, boot time and the guest console log
#   GEARC_VM_KERNEL=bzimage  boot vmlinuz (bzImage) instead of vmlinux via PVH
#   GEARC_VM_APPEND      extra kernel command line (e.g. "loglevel=7" to debug)
#   GEARC_VM_CPU         QEMU -cpu model (default max)
#
# Needs: qemu-system-x86 (qemu-system-x86_64), busybox-static, python3, apt.
set -euo pipefail

PROG=run_in_vcan_vm
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

die() { echo "$PROG: error: $*" >&2; exit 125; }
log() { if [ "${GEARC_VM_VERBOSE:-0}" = 1 ]; then echo "$PROG: $*" >&2; fi; }
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; }

# ---------------------------------------------------------------- arguments
TIMEOUT=300
WORKDIR=$PWD
OVERLAY=1
RW_DIRS=()
while [ $# -gt 0 ]; do
	case $1 in
	--timeout) [ $# -ge 2 ] || die "--timeout needs a value"; TIMEOUT=$2; shift 2 ;;
	--timeout=*) TIMEOUT=${1#*=}; shift ;;
	--workdir) [ $# -ge 2 ] || die "--workdir needs a value"; WORKDIR=$2; shift 2 ;;
	--workdir=*) WORKDIR=${1#*=}; shift ;;
	--rw) [ $# -ge 2 ] || die "--rw needs a value"; RW_DIRS+=("$2"); shift 2 ;;
	--rw=*) RW_DIRS+=("${1#*=}"); shift ;;
	--no-overlay) OVERLAY=0; shift ;;
	-h | --help) usage; exit 0 ;;
	--) shift; break ;;
	*) echo "$PROG: unexpected argument '$1' (missing '--' before the command?)" >&2; usage >&2; exit 125 ;;
	esac
done
[ $# -gt 0 ] || { usage >&2; die "no command given"; }
[[ $TIMEOUT =~ ^[1-9][0-9]*$ ]] || die "--timeout must be a positive integer (seconds), got '$TIMEOUT'"
[ -d "$WORKDIR" ] || die "--workdir '$WORKDIR' is not a directory"
WORKDIR=$(cd "$WORKDIR" && pwd -P)
for i in "${!RW_DIRS[@]}"; do
	[ -d "${RW_DIRS[$i]}" ] || die "--rw '${RW_DIRS[$i]}' is not a directory"
	RW_DIRS[$i]=$(cd "${RW_DIRS[$i]}" && pwd -P)
	[ "${RW_DIRS[$i]}" != / ] || die "--rw / is not allowed"
done

CACHE=${GEARC_VM_CACHE:-${HOME:-/root}/.cache/gearc-vm}
MEM=${GEARC_VM_MEM:-1024}
GRACE=${GEARC_VM_BOOT_GRACE:-120}
QEMU=qemu-system-x86_64
PYTHON=$(command -v python3 || true)

# Modules to load, in this order (dependencies found in .modinfo are added in
# front automatically; built-in or absent ones are skipped).
MODULES=(virtio_ring virtio virtio_pci_modern_dev virtio_pci_legacy_dev virtio_pci
	9pnet 9pnet_virtio netfs fscache 9p overlay can can-raw can-dev vcan)

# ---------------------------------------------------------------- prerequisites
apt_updated=0
apt_update_once() {
	[ "$apt_updated" = 0 ] || return 1
	apt_updated=1
	log "running apt-get update"
	DEBIAN_FRONTEND=noninteractive apt-get update -qq >&2 || true
}
ensure_tool() { # ensure_tool CMD DEBIAN_PACKAGE
	command -v "$1" >/dev/null 2>&1 && return 0
	[ "$(id -u)" = 0 ] || die "$1 not found: install package $2"
	log "installing $2"
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$2" >&2 ||
		{ apt_update_once; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$2" >&2; } ||
		die "cannot install $2"
	command -v "$1" >/dev/null 2>&1 || die "$1 still not found after installing $2"
}
ensure_tool "$QEMU" qemu-system-x86
ensure_tool dpkg-deb dpkg
ensure_tool apt-get apt
ensure_tool ip iproute2     # busybox ip cannot create vcan: the guest uses the host's
ensure_tool cansend can-utils
[ -n "$PYTHON" ] || die "python3 not found (needed to extract vmlinux)"
BUSYBOX=/bin/busybox
if [ ! -x "$BUSYBOX" ] || ldd "$BUSYBOX" >/dev/null 2>&1; then
	# missing or dynamically linked (the plain "busybox" package): get busybox-static
	[ "$(id -u)" = 0 ] || die "need a static busybox in $BUSYBOX: install busybox-static"
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq busybox-static >&2 ||
		{ apt_update_once; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq busybox-static >&2; } ||
		die "cannot install busybox-static"
	[ -x "$BUSYBOX" ] && ! ldd "$BUSYBOX" >/dev/null 2>&1 || die "$BUSYBOX is not a static busybox"
fi

mkdir -p "$CACHE" || die "cannot create cache dir $CACHE"
CACHE=$(cd "$CACHE" && pwd -P)

# ---------------------------------------------------------------- kernel
# The package that the meta-package linux-image-amd64 depends on, e.g.
# linux-image-6.1.0-58-amd64, and its candidate version.
resolve_kernel_pkg() {
	KPKG=$(apt-cache depends linux-image-amd64 2>/dev/null |
		awk '$1 ~ /^\|?Depends:$/ && $2 ~ /^linux-image-/ {print $2; exit}') || KPKG=
	KVER_DEB=
	if [ -n "$KPKG" ]; then
		KVER_DEB=$(apt-cache show --no-all-versions "$KPKG" 2>/dev/null |
			awk '/^Version:/ {print $2; exit}') || KVER_DEB=
	fi
	[ -n "$KPKG" ] && [ -n "$KVER_DEB" ]
}

# Build $1 (a fresh dir): vmlinux, vmlinuz, modules/*.ko, modules.order, kernel.release
build_kernel_dir() {
	# (called in an "||" context, so set -e is off here: check each step)
	local out=$1 deb=$2 x rel kmod m
	x=$(mktemp -d "$CACHE/extract.XXXXXX")
	log "extracting $(basename "$deb")"
	dpkg-deb -x "$deb" "$x" || { rm -rf "$x"; return 1; }
	rel=$(ls "$x/lib/modules" | head -n1)
	[ -n "$rel" ] && [ -f "$x/boot/vmlinuz-$rel" ] || { rm -rf "$x"; echo "no kernel in $deb" >&2; return 1; }
	kmod=$x/lib/modules/$rel
	echo "$rel" >"$out/kernel.release" &&
		cp "$x/boot/vmlinuz-$rel" "$out/vmlinuz" || { rm -rf "$x"; return 1; }
	cp "$x/boot/config-$rel" "$out/config" 2>/dev/null || true
	"$PYTHON" "$HERE/extract_vmlinux.py" "$out/vmlinuz" "$out/vmlinux" 2>"$x/extract.log" ||
		{ cat "$x/extract.log" >&2; rm -rf "$x"; return 1; }
	log "$(cat "$x/extract.log")"
	mkdir -p "$out/modules"
	: >"$out/modules.order"
	: >"$out/modules.skipped"
	declare -A seen=()
	add_module() { # depth-first: dependencies before the module
		local name=$1 norm file ko deps d
		norm=${name//-/_}
		[ -z "${seen[$norm]:-}" ] || return 0
		seen[$norm]=1
		if grep -qE "/(${norm}|${norm//_/-})\.ko$" "$kmod/modules.builtin" 2>/dev/null; then
			echo "$name builtin" >>"$out/modules.skipped"
			return 0
		fi
		file=$(find "$kmod/kernel" -type f \( -name "$norm.ko*" -o -name "${norm//_/-}.ko*" \) | head -n1)
		if [ -z "$file" ]; then
			echo "$name absent" >>"$out/modules.skipped"
			return 0
		fi
		ko=$out/modules/$norm.ko
		# Debian's busybox insmod reads .ko.xz but not .ko.zst: always store plain .ko
		case $file in
		*.ko) cp "$file" "$ko" || return 1 ;;
		*.ko.xz) xz -dc "$file" >"$ko" || return 1 ;;
		*.ko.zst) zstd -dcq "$file" >"$ko" || return 1 ;;
		*.ko.gz) gzip -dc "$file" >"$ko" || return 1 ;;
		*) echo "unknown module format: $file" >&2; return 1 ;;
		esac
		deps=$(tr '\0' '\n' <"$ko" | sed -n 's/^depends=//p' | head -n1 | tr ',' ' ')
		for d in $deps; do add_module "$d" || return 1; done
		echo "$norm" >>"$out/modules.order"
	}
	for m in "${MODULES[@]}"; do add_module "$m" || { rm -rf "$x"; return 1; }; done
	rm -rf "$x"
}

ensure_kernel() {
	local cand deb tmpk
	if ! resolve_kernel_pkg; then
		apt_update_once || true
		resolve_kernel_pkg || KPKG=
	fi
	if [ -z "$KPKG" ]; then
		# No apt lists (offline?): fall back to the newest kernel already cached.
		cand=$(ls -d "$CACHE"/kernel-linux-image-*/ 2>/dev/null | sort -V | tail -n1) || true
		[ -n "$cand" ] && [ -f "$cand/.complete" ] ||
			die "cannot resolve the kernel package of linux-image-amd64 (apt-cache depends) and nothing cached in $CACHE"
		KDIR=${cand%/}
		log "apt lookup failed; using cached $(basename "$KDIR")"
		return 0
	fi
	KDIR=$CACHE/kernel-${KPKG}_${KVER_DEB//:/%}
	[ -f "$KDIR/.complete" ] && return 0

	exec 9>"$CACHE/.lock"
	flock 9
	if [ ! -f "$KDIR/.complete" ]; then
		mkdir -p "$CACHE/debs"
		deb=$(ls "$CACHE/debs/${KPKG}_${KVER_DEB//:/%3a}_"*.deb 2>/dev/null | head -n1) || true
		if [ -z "$deb" ]; then
			log "downloading $KPKG=$KVER_DEB"
			dl() { (cd "$CACHE/debs" && apt-get download -qq -o APT::Sandbox::User=root "$KPKG=$KVER_DEB" >&2); }
			if ! dl; then
				apt_update_once || true
				resolve_kernel_pkg || die "cannot resolve the kernel package after apt-get update"
				KDIR=$CACHE/kernel-${KPKG}_${KVER_DEB//:/%}
				dl || die "apt-get download $KPKG=$KVER_DEB failed"
			fi
			deb=$(ls "$CACHE/debs/${KPKG}_"*.deb | sort -V | tail -n1)
		fi
		if [ ! -f "$KDIR/.complete" ]; then
			tmpk=$(mktemp -d "$CACHE/kbuild.XXXXXX")
			build_kernel_dir "$tmpk" "$deb" || { rm -rf "$tmpk"; die "preparing the kernel from $deb failed"; }
			rm -rf "$KDIR"
			mv "$tmpk" "$KDIR"
			touch "$KDIR/.complete"
			# drop other kernel versions (.debs and prepared dirs)
			find "$CACHE/debs" -name 'linux-image-*.deb' ! -path "$deb" -delete 2>/dev/null || true
			find "$CACHE" -mindepth 1 -maxdepth 1 -type d -name 'kernel-linux-image-*' ! -path "$KDIR" \
				-exec rm -rf {} + 2>/dev/null || true
		fi
	fi
	flock -u 9
	exec 9>&-
}

# ---------------------------------------------------------------- initramfs
ensure_initramfs() {
	local key root tmpi
	key=$(cat "$HERE/init.sh" "$BUSYBOX" "$KDIR/modules.order" | sha256sum | cut -c1-16)
	INITRD=$KDIR/initramfs-$key.cpio
	[ -f "$INITRD" ] && return 0
	root=$(mktemp -d "${TMPDIR:-/tmp}/gearc-initramfs.XXXXXX")
	mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,dev,proc,sys,host,out,lower,upper,lib/modules}
	cp "$BUSYBOX" "$root/bin/busybox"
	cp "$HERE/init.sh" "$root/init"
	chmod 0755 "$root/init" "$root/bin/busybox"
	cp "$KDIR"/modules/*.ko "$root/lib/modules/" 2>/dev/null || true
	cp "$KDIR/modules.order" "$root/modules.order"
	# the kernel opens /dev/console before running /init
	mknod -m 600 "$root/dev/console" c 5 1 2>/dev/null || true
	tmpi=$(mktemp "$KDIR/initramfs.XXXXXX")
	(cd "$root" && find . -mindepth 1 | LC_ALL=C sort | "$BUSYBOX" cpio -o -H newc -R 0:0 >"$tmpi" 2>/dev/null) ||
		{ rm -rf "$root" "$tmpi"; die "building the initramfs failed"; }
	rm -rf "$root"
	chmod 0644 "$tmpi"
	mv "$tmpi" "$INITRD"
	find "$KDIR" -name 'initramfs-*.cpio' ! -path "$INITRD" -delete 2>/dev/null || true
}

ensure_kernel
ensure_initramfs
log "kernel $(cat "$KDIR/kernel.release") from $KDIR"

# ---------------------------------------------------------------- run
TMP=$(mktemp -d "${TMPDIR:-/tmp}/gearc-vm.XXXXXX")
QPID=
TAILPIDS=()
cleanup() {
	local p
	if [ -n "$QPID" ]; then kill "$QPID" 2>/dev/null || true; wait "$QPID" 2>/dev/null || true; fi
	for p in "${TAILPIDS[@]}"; do kill "$p" 2>/dev/null || true; done
	rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
OUT=$TMP/out
mkdir -p "$OUT"

# cmd.sh runs under the host's bash inside the chroot
{
	echo '# generated by run_in_vcan_vm.sh'
	while IFS= read -r name; do
		case $name in
		BASH_* | SHELLOPTS | BASHOPTS | SHLVL | PWD | OLDPWD | _ | HOSTNAME | PPID | UID | EUID) continue ;;
		esac
		[[ $name =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || continue
		printf 'export %s=%q\n' "$name" "${!name}"
	done < <(compgen -e)
	# pyenv shims fork a dozen processes per call, ~5 s under TCG: put the
	# interpreter pyenv picks for WORKDIR directly in front of PATH instead.
	# (only when python3 on PATH really is the shim, e.g. not inside an activated venv)
	if [[ $(command -v python3 || true) == */.pyenv/shims/python3 ]] && command -v pyenv >/dev/null 2>&1; then
		pybin=$(cd "$WORKDIR" && pyenv which python3 2>/dev/null) && pybin=$(dirname "$pybin") &&
			printf 'export PATH=%q:"$PATH"\n' "$pybin" || true
	fi
	echo 'export GEARC_IN_VCAN_VM=1'
	echo 'export GEARC_VM_OUT=/tmp/.gearc-vm'
	printf 'cd -- %q || exit 125\n' "$WORKDIR"
	printf 'exec'
	printf ' %q' "$@"
	echo
} >"$OUT/cmd.sh"
{
	printf 'GEARC_TIMEOUT=%s\nGEARC_OVERLAY=%s\nGEARC_NRW=%s\n' "$TIMEOUT" "$OVERLAY" "${#RW_DIRS[@]}"
	for i in "${!RW_DIRS[@]}"; do printf 'GEARC_RW_%s=%q\n' "$i" "${RW_DIRS[$i]}"; done
} >"$OUT/params.sh"
: >"$OUT/stdout"
: >"$OUT/stderr"

if [ "${GEARC_VM_KERNEL:-vmlinux}" = bzimage ]; then
	KERNEL=$KDIR/vmlinuz
else
	# Uncompressed ELF vmlinux booted through its PVH entry point: skips the
	# (slow under TCG) in-guest decompression, ~2x faster to userspace.
	KERNEL=$KDIR/vmlinux
fi
QARGS=(
	-accel tcg -M pc -cpu "${GEARC_VM_CPU:-max}" -smp 1 -m "$MEM"
	-nodefaults -no-user-config -display none -nic none -no-reboot
	-serial "file:$TMP/console.log"
	-kernel "$KERNEL" -initrd "$INITRD"
	-append "console=ttyS0 quiet loglevel=4 panic=-1 mitigations=off i8042.noaux i8042.nokbd i8042.nopnp nokaslr tsc=reliable no_timer_check ${GEARC_VM_APPEND:-}"
	-fsdev "local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap"
	-device "virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot"
	-fsdev "local,id=gearcout,path=$OUT,security_model=none,multidevs=remap"
	-device "virtio-9p-pci,fsdev=gearcout,mount_tag=gearcout"
)
for i in "${!RW_DIRS[@]}"; do
	QARGS+=(-fsdev "local,id=rw$i,path=${RW_DIRS[$i]},security_model=none,multidevs=remap"
		-device "virtio-9p-pci,fsdev=rw$i,mount_tag=rw$i")
done

T0=$(date +%s.%N)
"$QEMU" "${QARGS[@]}" </dev/null >"$TMP/qemu.log" 2>&1 &
QPID=$!
# stream CMD's output while it runs
tail -n +1 -s 0.2 -f --pid="$QPID" "$OUT/stdout" &
TAILPIDS+=($!)
tail -n +1 -s 0.2 -f --pid="$QPID" "$OUT/stderr" >&2 &
TAILPIDS+=($!)

LIMIT=$((TIMEOUT + GRACE))
timed_out=0
SECONDS=0
while kill -0 "$QPID" 2>/dev/null; do
	if [ "$SECONDS" -ge "$LIMIT" ]; then
		timed_out=1
		kill "$QPID" 2>/dev/null || true
		sleep 1
		kill -9 "$QPID" 2>/dev/null || true
		break
	fi
	sleep 0.2
done
qrc=0
wait "$QPID" || qrc=$?
QPID=
for p in "${TAILPIDS[@]}"; do wait "$p" 2>/dev/null || true; done
TAILPIDS=()

show_console() {
	echo "$PROG: ---- guest console (last 40 lines) ----" >&2
	tail -n 40 "$TMP/console.log" >&2 2>/dev/null || true
	if [ -s "$TMP/qemu.log" ]; then
		echo "$PROG: ---- qemu (exit $qrc) ----" >&2
		tail -n 20 "$TMP/qemu.log" >&2
	fi
}
if [ "${GEARC_VM_VERBOSE:-0}" = 1 ]; then
	show_console
	if [ -f "$OUT/started" ]; then
		# file mtime is host time when the guest created it
		awk -v t0="$T0" -v ts="$(stat -c %.9Y "$OUT/started")" -v up="$(cut -d' ' -f1 "$OUT/started")" \
			'BEGIN { printf "run_in_vcan_vm: host start -> CMD start %.2fs (guest uptime %ss)\n", ts - t0, up }' >&2
	fi
	awk -v t0="$T0" -v t1="$(date +%s.%N)" 'BEGIN { printf "run_in_vcan_vm: total wall time %.2fs\n", t1 - t0 }' >&2
fi

if [ -f "$OUT/rc" ]; then
	rc=$(cat "$OUT/rc")
	[[ $rc =~ ^[0-9]+$ ]] || { show_console; die "bad result file content: '$rc'"; }
	if [ "$rc" = 124 ]; then
		echo "$PROG: command timed out after ${TIMEOUT}s inside the VM" >&2
	fi
	exit "$rc"
fi
if [ "$timed_out" = 1 ] && [ -f "$OUT/started" ]; then
	echo "$PROG: command did not finish within ${TIMEOUT}s (+${GRACE}s grace): VM killed" >&2
	exit 124
fi
[ "${GEARC_VM_VERBOSE:-0}" = 1 ] || show_console
if [ -s "$OUT/vm_error" ]; then
	die "VM setup failed: $(cat "$OUT/vm_error")"
elif [ "$timed_out" = 1 ]; then
	die "VM did not boot to the command within $LIMIT s: killed"
else
	die "VM exited (qemu status $qrc) without a result file: the VM could not boot or CMD was not run"
fi
