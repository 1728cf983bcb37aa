#!/bin/busybox sh
# /init of the gearc vcan VM initramfs (busybox ash, PID 1).
# Built into the initramfs by run_in_vcan_vm.sh; not meant to run on the host.
#
# Loads the modules listed in /modules.order, mounts the host root (9p tag
# "hostroot", read-only) and the results share (9p tag "gearcout", read-write),
# creates vcan0, chroots into the host root, runs /out/cmd.sh there with a
# timeout, writes the exit code to /out/rc and powers off.
# Parameters come from /out/params.sh (written by the host script).

/bin/busybox mkdir -p /bin /sbin /usr/bin /usr/sbin /proc /sys /dev /host /out /lower /upper
/bin/busybox --install -s
export PATH=/bin:/sbin:/usr/bin:/usr/sbin

mount -t devtmpfs devtmpfs /dev 2>/dev/null
exec </dev/console >/dev/console 2>&1
mount -t proc proc /proc
mount -t sysfs sysfs /sys

log() { echo "gearc-vm: $*"; }
halt_vm() {
	sync
	poweroff -f
	echo o >/proc/sysrq-trigger
	sleep 5
	exit 1  # PID 1 exiting panics; panic=-1 + -no-reboot ends QEMU
}
fail() {
	log "FATAL: $*"
	[ -d /out/. ] && echo "$*" >/out/vm_error 2>/dev/null
	halt_vm
}

while read -r m; do
	[ -n "$m" ] || continue
	insmod "/lib/modules/$m.ko" || log "insmod $m failed"
done </modules.order

MSIZE=512000
NINEP="trans=virtio,version=9p2000.L,msize=$MSIZE"
# The host root is read-only for the guest: let it cache metadata and pages.
ROOTOPT="cache=loose"

mount -t 9p -o "$NINEP" gearcout /out || fail "cannot mount results share (9p tag gearcout)"
[ -r /out/params.sh ] || fail "/out/params.sh missing"
# Sets: GEARC_OVERLAY (0/1), GEARC_NRW, GEARC_RW_<i> (absolute host paths)
. /out/params.sh

if [ "$GEARC_OVERLAY" = 1 ]; then
	# Host root read-only as the lower layer, writes go to a tmpfs (discarded).
	mount -t 9p -o "ro,$ROOTOPT,$NINEP" hostroot /lower || fail "cannot mount host root (9p tag hostroot)"
	mount -t tmpfs -o mode=0755 tmpfs /upper || fail "cannot mount tmpfs for overlay"
	mkdir -p /upper/u /upper/w
	mount -t overlay -o lowerdir=/lower,upperdir=/upper/u,workdir=/upper/w overlay /host ||
		fail "cannot mount overlay over the host root"
else
	mount -t 9p -o "ro,$ROOTOPT,$NINEP" hostroot /host || fail "cannot mount host root (9p tag hostroot)"
fi

R=/host
mount -t proc proc $R/proc || fail "mount $R/proc"
mount -t sysfs sysfs $R/sys || fail "mount $R/sys"
mount -t devtmpfs devtmpfs $R/dev || fail "mount $R/dev"
mkdir -p $R/dev/pts $R/dev/shm
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts $R/dev/pts
mount -t tmpfs -o mode=1777 tmpfs $R/dev/shm
[ -e $R/dev/fd ] || ln -s /proc/self/fd $R/dev/fd
[ -e $R/dev/stdin ] || ln -s /proc/self/fd/0 $R/dev/stdin
[ -e $R/dev/stdout ] || ln -s /proc/self/fd/1 $R/dev/stdout
[ -e $R/dev/stderr ] || ln -s /proc/self/fd/2 $R/dev/stderr
if [ "$GEARC_OVERLAY" != 1 ]; then
	# Without the overlay the root is read-only: give the usual scratch dirs a tmpfs.
	mount -t tmpfs -o mode=1777 tmpfs $R/tmp || fail "mount $R/tmp"
	[ -d $R/run ] && mount -t tmpfs -o mode=0755 tmpfs $R/run
fi
mkdir -p $R/tmp/.gearc-vm || fail "mkdir $R/tmp/.gearc-vm"
mount --bind /out $R/tmp/.gearc-vm || fail "bind-mount results share"

i=0
while [ "$i" -lt "${GEARC_NRW:-0}" ]; do
	eval "p=\$GEARC_RW_$i"
	mount -t 9p -o "$NINEP" "rw$i" "$R$p" || fail "cannot mount --rw share $p"
	i=$((i + 1))
done

hostname gearc-vm
ip link set lo up
if ! ip link add dev vcan0 type vcan 2>/dev/null; then
	# busybox ip does not know "type vcan": use the host's iproute2 from the chroot
	chroot $R ip link add dev vcan0 type vcan || fail "cannot create vcan0"
fi
ip link set up vcan0 || chroot $R ip link set up vcan0 || fail "cannot bring vcan0 up"

cat /proc/uptime >/out/started
chroot $R /usr/bin/timeout -k 10 "$GEARC_TIMEOUT" /bin/bash /tmp/.gearc-vm/cmd.sh \
	</dev/null >/out/stdout 2>/out/stderr
rc=$?
cat /proc/uptime >/out/finished
echo "$rc" >/out/rc.tmp && mv /out/rc.tmp /out/rc
halt_vm
