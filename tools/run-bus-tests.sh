#!/usr/bin/env bash
# The bus tests (ctest label vcan) on real SocketCAN, and each other vcan provider that works here.
#   tools/run-bus-tests.sh [BUILD_DIR]        (default build/host-release; after the host build)
#
# 1. tools/vcan-run --providers: which provider the tests get here (native vcan0, user-mode Linux,
#    a qemu guest) and why the others are not used; printed, and kept in BUILD_DIR/bus-providers.txt.
# 2. Every vcan test once, one at a time (they share vcan0 natively).
# 3. No second tries: a failed test fails the stage. The real-time tests (label realtime) judge
#    what the firmware decides against the time the environment gave it (a stall of the emulated
#    kernel is measured, not guessed: tests/faults/faults_test.sh, bus_latency.py), so that a
#    pass or a fail is the code's.
# 4. The fault cases keep their figures in BUILD_DIR/faults-figures (WINDHOVER_FAULTS_KEEP), and
#    tools/faults-table --check-complete makes docs/faults.md's fault table from them into
#    BUILD_DIR/faults-table.md: it fails if a flight has no row, so the table's reader and the
#    cases cannot drift apart.
# 5. Each other provider that works here (not the one auto picked) runs the vcan-run self-test and
#    a lockstep flight (ctest label vcan-forced, tests named *.PROVIDER), so that a provider that
#    breaks is seen on any machine, not only where it is the default. No retries.
set -u -o pipefail
cd "$(dirname "$0")/.."
build=${1:-build/host-release}
[ -f "$build/CTestTestfile.cmake" ] || { echo "run-bus-tests: $build is not a build folder (build it first)" >&2; exit 2; }

tools/vcan-run --providers | tee "$build/bus-providers.txt"
auto=$(awk '$1 == "auto:" {print $2}' "$build/bus-providers.txt")
[ -n "$auto" ] && [ "$auto" != none ] || { echo "run-bus-tests: no vcan provider works here (above: why)" >&2; exit 1; }

ctest=(ctest --test-dir "$build" --output-on-failure --timeout 900)
failed_log="$build/Testing/Temporary/LastTestsFailed.log"
# The names of the tests that ctest's last run failed.
last_failed() { [ -f "$failed_log" ] && sed 's/^[0-9]*://' "$failed_log"; }

mapfile -t bus_tests < <("${ctest[@]}" -N -L '^vcan$' | sed -n 's/^ *Test *#[0-9]*: //p')
((${#bus_tests[@]})) || { echo "run-bus-tests: no test has the label vcan in $build" >&2; exit 1; }
echo "== bus tests: the ${#bus_tests[@]} vcan tests once each (provider: $auto)"
rm -f "$failed_log"
export WINDHOVER_FAULTS_KEEP="$PWD/$build/faults-figures"
[[ $build = /* ]] && WINDHOVER_FAULTS_KEEP="$build/faults-figures"
rm -rf "$WINDHOVER_FAULTS_KEEP"
"${ctest[@]}" -L '^vcan$'
first_status=$?
mapfile -t failed < <(last_failed)
if ((first_status != 0 && ${#failed[@]} == 0)); then
  echo "run-bus-tests: ctest exited $first_status without naming a failed test" >&2
  exit 1
fi

status=0
for t in "${failed[@]}"; do
  echo "   $t failed"
  status=1
done
if ((status == 0)); then
  echo "== bus tests: the fault table from the cases' figures (tools/faults-table --check-complete)"
  tools/faults-table --from "$WINDHOVER_FAULTS_KEEP" --check-complete >"$build/faults-table.md" ||
    { cat "$build/faults-table.md"; status=1; }
fi
unset WINDHOVER_FAULTS_KEEP

for p in uml qemu; do
  [ "$p" = "$auto" ] && continue
  if grep -q "^$p: *works" "$build/bus-providers.txt"; then
    echo "== bus tests: the provider $p, forced (self-test and a lockstep flight)"
    "${ctest[@]}" -L '^vcan-forced$' -R "\\.$p\$" || status=1
  else
    echo "== bus tests: the provider $p does not work here, not forced: $(grep "^$p:" "$build/bus-providers.txt")"
  fi
done
exit $status
