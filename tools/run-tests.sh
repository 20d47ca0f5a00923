#!/usr/bin/env bash
# Builds everything and runs every test: the host suite (unit, closed-loop, bus tests on a real
# vcan0, natively or inside user-mode Linux via tools/vcan-run). .ci/run calls exactly this.
#   tools/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/deps.sh
windhover_install_deps tests

build=build/host-release
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
ctest --test-dir "$build" -j2 --output-on-failure --timeout 600
