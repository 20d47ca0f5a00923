#!/usr/bin/env bash
# Installs the Debian 12 packages a Windhover job needs, or, when not root, prints the exact
# apt-get line. Sourced by run-paper.sh and run-tests.sh; usable alone:
#   tools/deps.sh paper     # what the paper scenario needs (build, run, plot)
#   tools/deps.sh tests     # everything the full test suite needs
set -euo pipefail

windhover_packages() {
  local set=$1
  local base="build-essential cmake libeigen3-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib"
  case "$set" in
    paper) echo "$base" ;;
    tests) echo "$base can-utils user-mode-linux qemu-system-x86 busybox-static cpio xz-utils kmod iproute2 gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib g++-aarch64-linux-gnu qemu-system-arm qemu-user-static clang libclang-rt-14-dev clang-format clang-tidy valgrind slurm-wlm munge parallel" ;;
    *) echo "deps.sh: unknown package set '$set' (use paper or tests)" >&2; return 2 ;;
  esac
}

# Installs what is missing; returns non-zero (after printing the apt-get line) when it cannot.
windhover_install_deps() {
  local set=$1
  local wanted missing=()
  wanted=$(windhover_packages "$set")
  for p in $wanted; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  # The bus tests' qemu guest (tools/vcan/qemu.sh) downloads the kernel package that
  # linux-image-amd64 depends on, which apt knows only after an apt-get update.
  local lists_stale=0
  if [ "$set" = tests ] && ! apt-cache show linux-image-amd64 >/dev/null 2>&1; then
    lists_stale=1
  fi
  if [ ${#missing[@]} -eq 0 ] && [ $lists_stale = 0 ]; then
    return 0
  fi
  if [ ${#missing[@]} -eq 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
      echo "Note: apt does not know linux-image-amd64, which the bus tests' qemu guest needs where" >&2
      echo "neither a native vcan0 nor user-mode Linux works. If so, run: sudo apt-get update" >&2
      return 0
    fi
    echo "Updating the package lists (apt-get update): the bus tests' qemu guest needs linux-image-amd64" >&2
    apt-get update -qq
    return 0
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "Missing Debian packages. Install them with:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    return 1
  fi
  echo "Installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  windhover_install_deps "${1:-tests}"
fi
