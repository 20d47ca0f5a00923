#!/usr/bin/env bash
# shellcheck disable=SC2016  # the single-quoted $ are meant literally
# Tests tools/vcan-run in user-mode Linux: the command's exit status, stdout and stderr (without
# kernel messages), working directory and environment come back; vcan0 carries frames
# (cansend -> candump); --timeout gives 124; two runs at once do not disturb each other; and
# without user-mode Linux it exits 125 with the install line.
#   usage: vcan_run_test.sh PATH/TO/vcan-run
# Exit 77 (ctest: skipped) when user-mode Linux is not installed, unless CI=true.
set -u -o pipefail
vcan_run="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
work=$(mktemp -d "${TMPDIR:-/tmp}/vcan_run_test.XXXXXX")
trap 'rm -rf -- "$work"' EXIT

# Without user-mode Linux: 125 and what to install. No boot, so this runs first and anywhere.
WINDHOVER_UML_KERNEL=/nonexistent/linux.uml "$vcan_run" --mode uml -- true \
  >"$work/out" 2>"$work/err"
status=$?
((status == 125)) || fail "missing UML: exit status $status, expected 125"
grep -q 'apt-get install -y user-mode-linux kmod can-utils iproute2' "$work/err" ||
  fail "missing UML: no apt-get line in: $(cat "$work/err")"
grep -q 'ip link add dev vcan0 type vcan && .*ip link set up vcan0' "$work/err" ||
  fail "missing UML: no ip link lines in: $(cat "$work/err")"

uml_kernel="${WINDHOVER_UML_KERNEL:-$(command -v linux.uml)}"
if [[ -z "$uml_kernel" || ! -x "$uml_kernel" ]]; then
  if [[ "${CI:-}" == true ]]; then
    echo "FAIL: CI=true and user-mode Linux is not installed"
    exit 1
  fi
  echo "SKIPPED: user-mode Linux is not installed (apt-get install -y user-mode-linux)"
  exit 77
fi

# Two machines at once (each with its own bus and result): the first checks status, streams,
# cwd, environment and that candump sees a frame on vcan0; the second runs into --timeout,
# which kills the command and gives 124, as timeout(1) does.
cd "$work" || exit 1
"$vcan_run" --mode uml --timeout 2 -- sleep 60 >"$work/t.out" 2>"$work/t.err" &
timed=$!
WINDHOVER_TEST_VALUE='two words $and "quotes"' CI=vcan-run-test \
  "$vcan_run" --mode uml -- bash -c '
    echo "cwd=$PWD"
    echo "value=$WINDHOVER_TEST_VALUE ci=$CI iface=$WINDHOVER_VCAN_IFACE run=$WINDHOVER_VCAN_RUN"
    echo "type=$(cat /sys/class/net/vcan0/type)"
    candump -n 1 -T 5000 vcan0 >candump.txt &
    sleep 0.5
    cansend vcan0 1ABCDE01#DEADBEEF
    wait
    echo "candump=$(tr -s " " <candump.txt)"
    echo "to stderr" >&2
    exit 3' >"$work/out" 2>"$work/err"
status=$?
((status == 3)) || fail "exit status $status, expected 3 (stderr: $(cat "$work/err"))"
grep -qx "cwd=$work" "$work/out" || fail "working directory not kept: $(cat "$work/out")"
grep -qxF 'value=two words $and "quotes" ci=vcan-run-test iface=vcan0 run=uml' "$work/out" ||
  fail "environment not passed: $(cat "$work/out")"
grep -qx 'type=280' "$work/out" || fail "vcan0 is not a CAN interface: $(cat "$work/out")"
grep -qx 'candump= vcan0 1ABCDE01 \[4\] DE AD BE EF' "$work/out" ||
  fail "candump did not see the frame: $(cat "$work/out")"
[[ "$(cat "$work/err")" == "to stderr" ]] || fail "stderr is not just the command's: $(cat "$work/err")"

wait "$timed"
status=$?
((status == 124)) || fail "timeout: exit status $status, expected 124 ($(cat "$work/t.err"))"
grep -q 'sending signal TERM' "$work/t.err" || fail "timeout: not reported: $(cat "$work/t.err")"

if ((failures)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all vcan-run checks passed"
