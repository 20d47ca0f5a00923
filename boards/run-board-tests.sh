#!/usr/bin/env bash
# Builds and tests the three boards, after the host build:
#   stm32h743      configure + build (image, .bin/.hex, size and stack reports; fails on heap use
#                  or a blown flash/RAM budget)
#   mps2-an500     configure + build + ctest: the Cortex-M7 equivalence runs in qemu-system-arm
#                  (controller and estimator) against the stimuli the host build recorded, their
#                  instruction counts and budgets, and the no-heap link rule
#   linux-aarch64  configure + build + ctest under qemu-aarch64-static
# The host's own board tests (STM32 drivers, stimulus replay) run in the host suite (label board).
#   boards/run-board-tests.sh [HOST_BUILD_DIR]      (default build/host-release)
set -euo pipefail
cd "$(dirname "$0")/.."
host=${1:-build/host-release}
stimulus=$(realpath -m "$host/tests/boards/equivalence/stimulus.bin")
if [ ! -f "$stimulus" ]; then
  cmake --build "$host" -j2 --target windhover_stimulus
fi
estimator_stimulus=$(realpath -m "$host/tests/boards/equivalence/estimator_stimulus.bin")
if [ ! -f "$estimator_stimulus" ]; then
  cmake --build "$host" -j2 --target windhover_estimator_stimulus
fi

step() {
  local name=$1
  shift
  local start=$SECONDS
  "$@"
  echo "board-tests: $name took $((SECONDS - start)) s"
}

step "stm32h743 configure+build" bash -c 'cmake --preset stm32h743 >/dev/null && cmake --build --preset stm32h743'
cat build/stm32h743/boards/stm32h743/windhover-stm32h743.size.txt
sed -n '1,4p' build/stm32h743/boards/stm32h743/windhover-stm32h743.stack.txt

step "mps2-an500 configure+build" bash -c "cmake --preset mps2-an500 -DWINDHOVER_STIMULUS_FILE='$stimulus' -DWINDHOVER_ESTIMATOR_STIMULUS_FILE='$estimator_stimulus' >/dev/null && cmake --build --preset mps2-an500"
step "mps2-an500 test" ctest --preset mps2-an500 -V

step "linux-aarch64 configure+build" bash -c 'cmake --preset linux-aarch64 >/dev/null && cmake --build --preset linux-aarch64'
step "linux-aarch64 test" ctest --preset linux-aarch64
