# The qemu provider of tools/vcan-run (sourced by it): a qemu-system-x86_64 guest that boots
# Debian's own kernel with a busybox initramfs and mounts this machine's / over virtio-9p, for
# machines whose kernel has no CAN and where user-mode Linux does not boot.
#
# The cache ($cache_dir/qemu/PACKAGE) holds, per kernel package:
#   root/boot/vmlinuz-VERSION, root/lib/modules/VERSION   the package, unpacked (dpkg -x), with
#                                                          the modules.dep that depmod makes
#   initramfs.KEY.cpio.gz                                  busybox, the virtio and 9p modules,
#                                                          initramfs-init.sh as /init; KEY changes
#                                                          with that script and busybox
#   ready                                                  written last: the unpacking completed
# and $cache_dir/qemu-kvm-probe.* the verdict of a KVM probe boot per CPU and host kernel.
# Nothing is installed on the host; preparing takes about 10 s once (70 MB download).

readonly initramfs_init="$script_dir/vcan/initramfs-init.sh"
qemu_why=""
qemu_bin=""
qemu_kernel_name=""   # the package, e.g. linux-image-6.1.0-58-amd64
qemu_kernel=""        # vmlinuz
qemu_initramfs=""
qemu_accel=""         # tcg or kvm
qemu_accel_why=""

# Checks the host programs the provider needs; sets qemu_why if one is missing.
qemu_available() {
  qemu_bin=$(command -v qemu-system-x86_64)
  if [[ -z "$qemu_bin" ]]; then
    qemu_why="qemu is not installed (no qemu-system-x86_64 in PATH)"
    return 1
  fi
  [[ "$(uname -m)" == x86_64 ]] || { qemu_why="the guest kernel is amd64; this machine is $(uname -m)"; return 1; }
  local tool
  for tool in cpio gzip xz depmod insmod ip timeout mount flock dpkg-deb; do
    if ! PATH=/usr/sbin:/usr/bin:/sbin:/bin command -v "$tool" >/dev/null; then
      qemu_why="'$tool' is missing (install cpio, kmod, iproute2)"
      return 1
    fi
  done
  # The initramfs has no C library: busybox must be the static one (ldd fails on it). (grep reads
  # the whole list: with -q it would stop early, and under pipefail busybox's SIGPIPE would count.)
  if [[ ! -x /bin/busybox ]] || ! /bin/busybox --list 2>/dev/null | grep -x switch_root >/dev/null ||
     ldd /bin/busybox >/dev/null 2>&1; then
    qemu_why="a static busybox is missing (install busybox-static)"
    return 1
  fi
  [[ -r "$initramfs_init" && -r "$guest_script" ]] ||
    { qemu_why="$initramfs_init or $guest_script is missing"; return 1; }
}

# The kernel package to use: the one linux-image-amd64 depends on in this machine's package
# lists, else the newest already in the cache.
qemu_find_package() {
  if [[ -n "${WINDHOVER_QEMU_KERNEL_DEB:-}" ]]; then
    [[ -r "$WINDHOVER_QEMU_KERNEL_DEB" ]] ||
      { qemu_why="WINDHOVER_QEMU_KERNEL_DEB=$WINDHOVER_QEMU_KERNEL_DEB cannot be read"; return 1; }
    qemu_kernel_name=$(dpkg-deb -f "$WINDHOVER_QEMU_KERNEL_DEB" Package 2>/dev/null)
    [[ "$qemu_kernel_name" == linux-image-* ]] ||
      { qemu_why="$WINDHOVER_QEMU_KERNEL_DEB is not a linux-image package"; return 1; }
    return 0
  fi
  qemu_kernel_name=$(apt-cache depends linux-image-amd64 2>/dev/null |
    awk '$1 == "Depends:" && $2 ~ /^linux-image-/ {print $2; exit}')
  [[ -n "$qemu_kernel_name" ]] && return 0
  local ready
  ready=$(ls -1d "$cache_dir"/qemu/linux-image-*/ready 2>/dev/null | sort -V | tail -n 1)
  if [[ -n "$ready" ]]; then
    qemu_kernel_name=$(basename "$(dirname "$ready")")
    return 0
  fi
  local sudo=""
  ((EUID == 0)) || sudo="sudo "
  qemu_why="no kernel package: apt-cache knows no linux-image-amd64 (run '${sudo}apt-get update'), and none is cached in $cache_dir/qemu"
  return 1
}

# Unpacks the kernel package into DIR/root (downloading it unless WINDHOVER_QEMU_KERNEL_DEB).
qemu_unpack_kernel() {
  local dir="$1" deb tmp
  tmp=$(mktemp -d "$dir/download.XXXXXX") || return 1
  if [[ -n "${WINDHOVER_QEMU_KERNEL_DEB:-}" ]]; then
    deb=$WINDHOVER_QEMU_KERNEL_DEB
  else
    # apt-get download as root warns that its sandbox user cannot write here; the file is fine.
    if ! (cd "$tmp" && apt-get download -q "$qemu_kernel_name") >"$dir/download.log" 2>&1; then
      qemu_why="'apt-get download $qemu_kernel_name' failed: $(grep -m1 -E '^E:' "$dir/download.log" || tail -n 1 "$dir/download.log")"
      rm -rf -- "$tmp"
      return 1
    fi
    deb=$(ls "$tmp"/*.deb)
  fi
  rm -rf -- "$dir/root"
  if ! dpkg-deb -x "$deb" "$dir/root" 2>"$dir/unpack.log"; then
    qemu_why="'dpkg-deb -x $deb' failed: $(tail -n 1 "$dir/unpack.log")"
    rm -rf -- "$tmp"
    return 1
  fi
  rm -rf -- "$tmp"
  local version
  version=$(ls "$dir/root/lib/modules" | head -n 1)
  if ! PATH=$PATH:/usr/sbin:/sbin depmod -b "$dir/root" "$version" 2>"$dir/unpack.log"; then
    qemu_why="depmod for $version failed: $(tail -n 1 "$dir/unpack.log")"
    return 1
  fi
  qemu_extract_vmlinux "$dir/root/boot/vmlinuz-$version" "$dir/root/boot/vmlinux-$version"
  echo "$version" >"$dir/ready"
}

# The uncompressed kernel (ELF) out of the bzImage, for qemu's PVH boot: it skips the BIOS and
# the kernel's own XZ decompression, which under TCG take 2.5 of a boot's 9 s (measured). Debian's
# amd64 kernel is XZ-compressed (CONFIG_KERNEL_XZ) and has CONFIG_PVH; with another compression
# nothing is extracted and the bzImage boots as usual.
qemu_extract_vmlinux() {
  local bzimage="$1" out="$2" offset
  offset=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$bzimage" | head -n 1 | cut -d: -f1)
  [[ "$offset" =~ ^[0-9]+$ ]] || return 0
  if tail -c +$((offset + 1)) "$bzimage" | xz -dc --single-stream >"$out.tmp" 2>/dev/null &&
     [[ "$(head -c 4 "$out.tmp" | od -An -c | tr -d ' ')" == 177ELF ]]; then
    mv -f -- "$out.tmp" "$out"
  else
    rm -f -- "$out.tmp"
  fi
}

# Packs the initramfs: busybox, the modules that mount 9p over virtio-pci, /init.
qemu_pack_initramfs() {
  local dir="$1" out="$2" version="$3" tree module
  local modules="$dir/root/lib/modules/$version"
  tree=$(mktemp -d "$dir/initramfs.XXXXXX") || return 1
  mkdir -p "$tree/bin" "$tree/modules"
  cp /bin/busybox "$tree/bin/busybox"
  cp "$initramfs_init" "$tree/init"
  chmod 0755 "$tree/init"
  local list
  if ! list=$(resolve_modules "$modules" virtio_pci 9pnet_virtio 9p); then
    qemu_why="the kernel $qemu_kernel_name: $module_why"
    rm -rf -- "$tree"
    return 1
  fi
  while IFS= read -r module; do
    cp "$module" "$tree/modules/"
    echo "${module##*/}" >>"$tree/modules.order"
  done <<<"$list"
  (cd "$tree" && find . | LC_ALL=C sort | cpio -o -H newc --quiet | gzip -1) >"$out.tmp" &&
    mv -f -- "$out.tmp" "$out"
  local status=$?
  rm -rf -- "$tree"
  ((status == 0)) || qemu_why="packing the initramfs $out failed"
  return $status
}

# Makes sure the cache holds the kernel, its modules and the initramfs; sets the qemu_* paths.
# Several vcan-run may prepare at once: a lock file serialises them.
qemu_prepare() {
  qemu_find_package || return 1
  local dir="$cache_dir/qemu/$qemu_kernel_name"
  mkdir -p "$dir" || { qemu_why="cannot create the cache $dir"; return 1; }
  local key
  key=$(cat "$initramfs_init" /bin/busybox | cksum | awk '{print $1}')
  (
    flock -w 600 9 || { echo "timed out waiting for the lock $dir/lock" >"$dir/prepare_error"; exit 1; }
    rm -f -- "$dir/prepare_error"
    if [[ ! -s "$dir/ready" ]]; then
      qemu_unpack_kernel "$dir" || { echo "$qemu_why" >"$dir/prepare_error"; exit 1; }
    fi
    if [[ ! -s "$dir/initramfs.$key.cpio.gz" ]]; then
      rm -f -- "$dir"/initramfs.*.cpio.gz
      qemu_pack_initramfs "$dir" "$dir/initramfs.$key.cpio.gz" "$(<"$dir/ready")" ||
        { echo "$qemu_why" >"$dir/prepare_error"; exit 1; }
    fi
  ) 9>"$dir/lock"
  if [[ -s "$dir/prepare_error" ]]; then
    qemu_why="preparing $dir: $(<"$dir/prepare_error")"
    return 1
  fi
  local version
  version=$(<"$dir/ready")
  qemu_kernel="$dir/root/boot/vmlinux-$version"
  [[ -r "$qemu_kernel" ]] || qemu_kernel="$dir/root/boot/vmlinuz-$version"
  qemu_initramfs="$dir/initramfs.$key.cpio.gz"
  [[ -r "$qemu_kernel" ]] || { qemu_why="$qemu_kernel is missing (remove $dir and run again)"; return 1; }
  guest_modules_from "$dir/root/lib/modules/$version" ||
    { qemu_why="the kernel $qemu_kernel_name: $module_why"; return 1; }
}

# KVM when /dev/kvm is usable and a probe boot with it ran a command (a KVM guest has been seen to
# hang before its first kernel message here), else TCG. The verdict is kept per CPU and host
# kernel. WINDHOVER_QEMU_ACCEL=tcg|kvm chooses without a probe.
qemu_pick_accel() {
  case "${WINDHOVER_QEMU_ACCEL:-auto}" in
    tcg) qemu_accel=tcg; qemu_accel_why="WINDHOVER_QEMU_ACCEL=tcg"; return 0 ;;
    kvm) qemu_accel=kvm; qemu_accel_why="WINDHOVER_QEMU_ACCEL=kvm"; return 0 ;;
    auto) ;;
    *) qemu_why="WINDHOVER_QEMU_ACCEL must be auto, tcg or kvm, not '$WINDHOVER_QEMU_ACCEL'"; return 1 ;;
  esac
  qemu_accel=tcg
  if [[ ! -r /dev/kvm || ! -w /dev/kvm ]]; then
    qemu_accel_why="software emulation: /dev/kvm is $([[ -e /dev/kvm ]] && echo "not usable by $(id -un)" || echo missing)"
    return 0
  fi
  local verdict_file="$cache_dir/qemu-kvm-probe.$(uname -r).$(cpu_key)"
  # timeout_sec 20: a boot that works takes about a second under KVM.
  if (qemu_accel=kvm; timeout_sec=20; probe_boot "$verdict_file" qemu); then
    qemu_accel=kvm; qemu_accel_why="a probe boot under KVM worked"
  else
    qemu_accel_why="software emulation: a probe boot under KVM $(cat "$verdict_file" 2>/dev/null || echo "could not be kept in $verdict_file") (verdict kept in $verdict_file)"
  fi
}

# The qemu command line. The serial console goes to the console log; quiet keeps the kernel's
# messages there to warnings. panic=-1 with -no-reboot makes a panic end qemu at once.
# TCG runs one host thread per virtual CPU (thread=multi), so a guest with two CPUs runs the
# controller and the plant of a SIL flight in parallel, as natively.
qemu_command() {
  local run_dir="$1" cpus="${WINDHOVER_QEMU_CPUS:-}"
  if [[ -z "$cpus" ]]; then
    cpus=$(nproc 2>/dev/null || echo 1)
    ((cpus > 4)) && cpus=4
  fi
  local accel=(-accel tcg,thread=multi -cpu max)
  [[ "$qemu_accel" == kvm ]] && accel=(-accel kvm -cpu host)
  # security_model: passthrough keeps owners and modes as the guest's root sets them, which only
  # works when qemu runs as root; as a user, "none" creates files as that user.
  local security=passthrough
  ((EUID == 0)) || security=none
  guest_cmd=("$qemu_bin" "${accel[@]}" -smp "$cpus" -m "${guest_mem:-1G}"
    -nodefaults -no-user-config -nographic -no-reboot -serial stdio -monitor none
    -kernel "$qemu_kernel" -initrd "$qemu_initramfs"
    -append "console=ttyS0 quiet loglevel=4 panic=-1 mitigations=off rdinit=/init windhover.init=$run_dir/init windhover.9p_cache=${WINDHOVER_QEMU_9P_CACHE:-mmap}"
    -fsdev "local,id=root,path=/,security_model=$security,multidevs=remap"
    -device virtio-9p-pci,fsdev=root,mount_tag=root)
}
