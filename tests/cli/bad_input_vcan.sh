#!/usr/bin/env bash
# The bad-interface rows (bad_input_vcan.tsv) where a real SocketCAN exists: inside
# tools/vcan-run with vcan0 and vcan1 up, plus vcan9 created and left down. Without any way to get
# a bus it skips (77), except under CI=true.
#   bad_input_vcan.sh BUILD_DIR
set -u -o pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
if [ -z "${WINDHOVER_VCAN_RUN:-}" ]; then
  "$root/tools/vcan-run" --iface vcan0 --iface vcan1 --timeout 300 -- "$0" "$@"
  status=$?
  if [ $status -eq 125 ] && [ "${CI:-}" != true ]; then
    echo "no CAN bus on this machine, skipped (under CI=true this fails)"; exit 77
  fi
  exit $status
fi
PATH="$PATH:/usr/sbin:/sbin"
ip link show vcan9 >/dev/null 2>&1 || ip link add dev vcan9 type vcan 2>/dev/null || {
  echo "cannot create vcan9 (need root, natively)"; exit 1; }
ip link set down vcan9 2>/dev/null
status=0
"$here/bad_input.sh" "$1" "$here/bad_input_vcan.tsv" || status=$?
[ "$WINDHOVER_VCAN_RUN" = native ] && ip link del dev vcan9 2>/dev/null
exit $status
