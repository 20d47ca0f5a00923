#!/usr/bin/env bash
# Builds everything and runs every test. .ci/run calls exactly this.
#   1. host build (build/host-release) and its suite: unit, closed-loop, comparison, fault model,
#      command-line errors, the boards' host-side driver tests
#   2. the bus tests on real SocketCAN (vcan0/vcan1: natively, or inside user-mode Linux or a qemu
#      guest through tools/vcan-run), one at a time, then each other provider that works here
#      forced for its self-test and a lockstep flight (tools/run-bus-tests.sh); one try each
#   3. the three boards: stm32h743 image, the Cortex-M7 run in qemu-system-arm, the aarch64 build
#      and its tests under qemu-aarch64-static (boards/run-board-tests.sh)
#   4. the sanitizer build (clang, ASan + UBSan; build/host-sanitize): the suite of 1 under the
#      sanitizers, then each libFuzzer target for 200,000 inputs
#   tools/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/deps.sh
windhover_install_deps tests

build=build/host-release
# Each stage's wall time and the number of tests its first ctest ran, one line a stage, for
# tools/stage-times (docs/testing.md's table of stages); each stage's output beside it.
stages=$build/run-tests-stages.tsv
mkdir -p "$build/run-tests-logs"
printf '# tools/run-tests.sh started %s on %s cores\n' "$(date -u +%Y-%m-%dT%H:%MZ)" "$(nproc)" >"$stages"

stage() {
  local name=$1 start=$SECONDS took tests log
  shift
  log=$build/run-tests-logs/${name%% *}-$((++stage_index)).log
  echo "== run-tests: $name"
  "$@" 2>&1 | tee "$log"
  took=$((SECONDS - start))
  echo "== run-tests: $name took $took s"
  tests=$(sed -n 's/^[0-9]*% tests passed, [0-9]* tests failed out of \([0-9]*\)$/\1/p' "$log" | head -n 1)
  printf '%s\t%s\t%s\n' "$name" "$took" "${tests:--}" >>"$stages"
}
stage_index=0

stage "host build" bash -c "cmake --preset host-release >/dev/null && cmake --build --preset host-release -j2"
stage "host tests" ctest --test-dir "$build" -j2 -LE vcan --output-on-failure --timeout 900
stage "bus tests (SocketCAN)" tools/run-bus-tests.sh "$build"
stage "boards" boards/run-board-tests.sh "$build"
# One clang build with ASan + UBSan on every object serves both: the whole non-bus suite under
# the sanitizers, then each fuzz target for 200,000 inputs (tests/fuzz/CMakeLists.txt).
stage "sanitizer build (clang, ASan + UBSan, fuzz targets)" bash -c \
  "cmake --preset host-sanitize >/dev/null && cmake --build --preset host-sanitize"
stage "suite under ASan + UBSan" ctest --preset host-sanitize
stage "fuzzing" ctest --preset fuzz
tools/stage-times --from "$stages" || echo "== run-tests: tools/stage-times could not make the table (above: why)"
echo "== run-tests: all passed"
