# The guest half of tools/vcan-run: runs as PID 1 inside user-mode Linux or the qemu guest.
#
# Sourced by the per-run init script that tools/vcan-run generates in its run directory, which
# sets these variables first:
#   VCAN_PROVIDER  uml or qemu
#   VCAN_RUN_DIR   host directory (seen through hostfs or 9p) with the job script; results go there
#   VCAN_IFACES    names of the vcan interfaces to create, space separated
#   VCAN_TIMEOUT   seconds the command may run before it is killed (exit status 124)
#   VCAN_MODULES   kernel modules to load, absolute paths in load order (can, can-raw, can-dev,
#                  vcan, then those of --module with what they depend on)
#
# It mounts what programs expect (proc, sys, devtmpfs, devpts, /dev/shm), loads the modules,
# creates the interfaces, runs "$VCAN_RUN_DIR/job" with its output in files, writes the exit
# status to "$VCAN_RUN_DIR/status" and powers off. If the setup fails it writes the reason to
# "$VCAN_RUN_DIR/setup_error" instead. The host's / is the root file system, so this machine's
# programs and files are used unchanged; /tmp is the host's /tmp.
#
# Every program started here costs the guest milliseconds (UML: each exec runs under ptrace; qemu:
# every instruction is translated), so this script uses shell built-ins where it can. PID 1 must
# never exit (the kernel would panic), so every path ends in power_off. "$VCAN_RUN_DIR/trace"
# records the uptime of each step.

export PATH=/usr/sbin:/usr/bin:/sbin:/bin
export LC_ALL=C

trace() {
  local up rest
  read -r up rest </proc/uptime
  echo "$up $*" >>"$VCAN_RUN_DIR/trace"
}

power_off() {
  sync  # UML's hostfs caches writes; sysrq and halt -f do not flush them
  echo o >/proc/sysrq-trigger
  halt -f
  while true; do sleep 60; done
}

setup_failed() {
  printf '%s\n' "$*" >"$VCAN_RUN_DIR/setup_error"
  echo "vcan-run guest: setup failed: $*"
  power_off
}

# UML's kernel mounts devtmpfs on /dev (CONFIG_DEVTMPFS_MOUNT); nothing may be created under /dev
# before it is, or it would land in the host's /dev. The qemu guest's initramfs mounted /proc and
# /dev and moved them here.
if [[ "$VCAN_PROVIDER" == uml ]]; then
  mount -t proc proc /proc || setup_failed "cannot mount /proc"
fi
trace "init started"
mounts=$(</proc/mounts)
[[ "$mounts" == *$'\ndevtmpfs /dev '* || "$mounts" == "devtmpfs /dev "* ]] ||
  setup_failed "devtmpfs is not mounted on /dev"
mount -t sysfs sysfs /sys || setup_failed "cannot mount /sys"
mkdir -p /dev/pts /dev/shm || setup_failed "cannot create /dev/pts and /dev/shm"
mount -t devpts devpts /dev/pts || setup_failed "cannot mount /dev/pts"
mount -t tmpfs -o mode=1777 tmpfs /dev/shm || setup_failed "cannot mount /dev/shm"
trace "mounted"

for module in $VCAN_MODULES; do
  insmod "$module" 2>>"$VCAN_RUN_DIR/setup.log" ||
    setup_failed "insmod $module failed (see $VCAN_RUN_DIR/setup.log)"
done
trace "modules loaded"

links="link set up lo"$'\n'
for iface in $VCAN_IFACES; do
  # MTU 72: CAN FD capable, so that --can-fd runs as well as classic CAN (docs/canfd.md). A new
  # vcan has it already; set anyway, before the link is up (a vcan takes a new MTU only while down).
  links+="link add dev $iface type vcan"$'\n'"link set $iface mtu 72"$'\n'"link set up $iface"$'\n'
done
ip -batch - <<<"$links" 2>>"$VCAN_RUN_DIR/setup.log" ||
  setup_failed "cannot create the vcan interfaces $VCAN_IFACES (see $VCAN_RUN_DIR/setup.log)"
trace "interfaces up: $VCAN_IFACES"

timeout --verbose --kill-after=5 "$VCAN_TIMEOUT" /bin/bash "$VCAN_RUN_DIR/job" \
  </dev/null >"$VCAN_RUN_DIR/stdout" 2>"$VCAN_RUN_DIR/stderr"
status=$?
trace "command exited with status $status"
echo "$status" >"$VCAN_RUN_DIR/status"
power_off
