#!/bin/busybox sh
# /init of the qemu guest's initramfs (tools/vcan/qemu.sh packs it with Debian's busybox-static
# and the virtio and 9p modules of Debian's kernel). It loads those modules, mounts this
# machine's / over virtio-9p (mount tag "root") and switch_roots into the run directory's init
# script, named on the kernel command line as windhover.init=PATH. It runs as PID 1, so every
# failure ends in a power-off (PID 1 must not exit) after a line on the console that starts with
# "vcan-run initramfs:", which tools/vcan-run shows with the console log.
/bin/busybox --install -s /bin
export PATH=/bin

power_off() {
  echo o >/proc/sysrq-trigger 2>/dev/null
  poweroff -f
  while :; do sleep 60; done
}
fail() {
  echo "vcan-run initramfs: $*"
  power_off
}

mkdir -p /proc /sys /dev /newroot
mount -t proc proc /proc || fail "cannot mount /proc"
mount -t devtmpfs devtmpfs /dev || fail "cannot mount devtmpfs on /dev"
# /modules.order: the modules of virtio-pci and 9p over virtio, dependencies first (modules.dep).
while read -r module; do
  insmod "/modules/$module" || fail "insmod $module failed"
done </modules.order

init="" cache=mmap
for word in $(cat /proc/cmdline); do
  case "$word" in
    windhover.init=*) init=${word#windhover.init=} ;;
    windhover.9p_cache=*) cache=${word#windhover.9p_cache=} ;;
  esac
done
[ -n "$init" ] || fail "no windhover.init= on the kernel command line"
# msize: 512 KiB messages instead of the default 8 KiB, for loading programs over 9p.
mount -t 9p -o "trans=virtio,version=9p2000.L,msize=524288,cache=$cache" root /newroot ||
  fail "cannot mount the host's / over virtio-9p (mount tag root)"
[ -x "/newroot$init" ] || fail "$init is not an executable on the host"
mount --move /dev /newroot/dev || fail "cannot move /dev"
mount --move /proc /newroot/proc || fail "cannot move /proc"
exec switch_root /newroot "$init"
