#!/usr/bin/env bash
# shellcheck disable=SC2016  # the single-quoted $ are meant literally
# Tests tools/vcan-run with one provider: the command's exit status, stdout and stderr (without
# kernel messages), working directory and environment come back; vcan0 carries frames
# (cansend -> candump); in a guest --timeout gives 124 and two runs at once do not disturb each
# other; a provider that cannot run exits 125 with the install line and why.
#   usage: vcan_run_test.sh PATH/TO/vcan-run [PROVIDER]
# PROVIDER: native, uml or qemu; default: WINDHOVER_VCAN_MODE if it names one, else the one
# --mode auto picks here (vcan-run --providers).
# Under CI=true a provider that does not work here is a failure; otherwise exit 77 (skipped).
set -u -o pipefail
vcan_run="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
provider=${2:-}
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
work=$(mktemp -d "${TMPDIR:-/tmp}/vcan_run_test.XXXXXX")
trap 'rm -rf -- "$work"' EXIT

# Providers that cannot run: 125, why, and what to install. No boot, so these run first and anywhere.
#   cannot_run WHAT MODE REASON_PATTERN INSTALL_LINE [VAR=VALUE]: vcan-run --mode MODE with VAR set
cannot_run() {
  local what=$1 mode=$2 reason=$3 install=$4 status
  env "$5" "$vcan_run" --mode "$mode" -- true >"$work/out" 2>"$work/err"
  status=$?
  ((status == 125)) || fail "$what: exit status $status, expected 125"
  grep -q -- "$reason" "$work/err" || fail "$what: the reason is not given in: $(cat "$work/err")"
  grep -qF -- "$install" "$work/err" || fail "$what: no '$install' in: $(cat "$work/err")"
  grep -q 'ip link add dev vcan0 type vcan && .*ip link set up vcan0' "$work/err" ||
    fail "$what: no ip link lines in: $(cat "$work/err")"
}
cannot_run "missing UML" uml 'user-mode Linux: WINDHOVER_UML_KERNEL=/nonexistent/linux.uml is not an executable' \
  'apt-get install -y user-mode-linux kmod can-utils iproute2' WINDHOVER_UML_KERNEL=/nonexistent/linux.uml
cannot_run "missing qemu kernel" qemu \
  'qemu guest: .*\(WINDHOVER_QEMU_KERNEL_DEB=/nonexistent/linux-image.deb cannot be read\|not installed\)' \
  'apt-get install -y qemu-system-x86 busybox-static cpio' WINDHOVER_QEMU_KERNEL_DEB=/nonexistent/linux-image.deb

# A user-mode Linux that panics at boot (as Debian's does on Xeons with AMX) is probed once, not
# picked by auto, and the reason is kept per CPU: a stand-in kernel prints that panic and counts
# its boots. The qemu guest's files come from the usual cache.
cache="${XDG_CACHE_HOME:-$HOME/.cache}/windhover/vcan"
mkdir -p "$work/cache" "$cache/qemu"
ln -s "$cache/qemu" "$work/cache/qemu"
cat >"$work/panicking-uml" <<EOF
#!/bin/sh
case "\$1" in --version) linux.uml --version 2>/dev/null || echo 6.1.176; exit 0 ;; esac
echo boot >>"$work/uml-boots"
echo "userspace - ptrace set fp regs failed, errno = 14"
echo "Kernel panic - not syncing: Attempted to kill init! exitcode=0x0000000b"
exit 1
EOF
chmod +x "$work/panicking-uml"
if [ -d /usr/lib/uml/modules ]; then  # the stand-in needs the modules of an installed UML
  for run in 1 2; do
    WINDHOVER_UML_KERNEL="$work/panicking-uml" WINDHOVER_VCAN_CACHE="$work/cache" \
      "$vcan_run" --providers >"$work/panic.$run" 2>&1
  done
  grep -q '^uml: *not used: a probe boot on this CPU failed (Kernel panic - not syncing' "$work/panic.1" ||
    fail "a panicking UML: not reported as such by --providers: $(cat "$work/panic.1")"
  grep -q '^auto: *uml' "$work/panic.1" && fail "a panicking UML is auto's pick: $(cat "$work/panic.1")"
  cmp -s "$work/panic.1" "$work/panic.2" || fail "the second --providers differs: $(cat "$work/panic.2")"
  [ "$(wc -l <"$work/uml-boots")" = 1 ] || fail "the panicking UML was booted $(wc -l <"$work/uml-boots") times, not once"
fi

# Which provider; --providers names one line per provider and auto's choice.
"$vcan_run" --providers >"$work/providers" 2>&1
cat "$work/providers"
for p in native uml qemu auto; do
  grep -q "^$p: *\(works\|not used\|native\|uml\|qemu\|none\)" "$work/providers" ||
    fail "--providers has no verdict for $p"
done
# The provider: the argument, else WINDHOVER_VCAN_MODE when it names one, else auto's pick.
[ -n "$provider" ] || case "${WINDHOVER_VCAN_MODE:-auto}" in native|uml|qemu) provider=$WINDHOVER_VCAN_MODE ;; esac
[ -n "$provider" ] || provider=$(awk '$1 == "auto:" {print $2}' "$work/providers")
if ! grep -q "^$provider: *works" "$work/providers"; then
  if [[ "${CI:-}" == true ]]; then
    echo "FAIL: CI=true and the provider '$provider' does not work here"
    exit 1
  fi
  echo "SKIPPED: the provider '$provider' does not work here"
  exit 77
fi
echo "provider: $provider"

# The first run checks status, streams, cwd, environment and that candump sees a frame on vcan0.
# In a guest a second one at the same time runs into --timeout, which kills the command and gives
# 124, as timeout(1) does.
cd "$work" || exit 1
if [[ $provider != native ]]; then
  "$vcan_run" --mode "$provider" --timeout 2 -- sleep 60 >"$work/t.out" 2>"$work/t.err" &
  timed=$!
fi
WINDHOVER_TEST_VALUE='two words $and "quotes"' CI=vcan-run-test \
  "$vcan_run" --mode "$provider" -- bash -c '
    echo "cwd=$PWD"
    echo "value=$WINDHOVER_TEST_VALUE ci=$CI iface=$WINDHOVER_VCAN_IFACE run=$WINDHOVER_VCAN_RUN"
    echo "type=$(cat /sys/class/net/vcan0/type)"
    candump -n 1 -T 10000 vcan0 >candump.txt &
    cd_pid=$!
    # candump has no "ready": under qemu'"'"'s TCG, beside a second guest booting, it took more than
    # 0.5 s to open its socket, and a frame sent before that is not seen. So the frame goes out
    # every 0.1 s until candump has taken one (-n 1: it exits then), for at most 10 s.
    for _ in $(seq 1 100); do
      cansend vcan0 1ABCDE01#DEADBEEF
      sleep 0.1
      kill -0 "$cd_pid" 2>/dev/null || break
    done
    wait "$cd_pid"
    echo "candump=$(tr -s " " <candump.txt)"
    echo "to stderr" >&2
    exit 3' >"$work/out" 2>"$work/err"
status=$?
((status == 3)) || fail "exit status $status, expected 3 (stderr: $(cat "$work/err"))"
grep -qx "cwd=$work" "$work/out" || fail "working directory not kept: $(cat "$work/out")"
grep -qxF "value=two words \$and \"quotes\" ci=vcan-run-test iface=vcan0 run=$provider" "$work/out" ||
  fail "environment not passed: $(cat "$work/out")"
grep -qx 'type=280' "$work/out" || fail "vcan0 is not a CAN interface: $(cat "$work/out")"
grep -qx 'candump= vcan0 1ABCDE01 \[4\] DE AD BE EF' "$work/out" ||
  fail "candump did not see the frame: $(cat "$work/out")"
[[ "$(cat "$work/err")" == "to stderr" ]] || fail "stderr is not just the command's: $(cat "$work/err")"

if [[ $provider != native ]]; then
  wait "$timed"
  status=$?
  ((status == 124)) || fail "timeout: exit status $status, expected 124 ($(cat "$work/t.err"))"
  grep -q 'sending signal TERM' "$work/t.err" || fail "timeout: not reported: $(cat "$work/t.err")"
fi

if ((failures)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all vcan-run checks passed ($provider)"
