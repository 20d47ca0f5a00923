#!/usr/bin/env bash
# The main job: builds Windhover and flies the paper's scenario (eq. 35 on the nominal plant with
# the paper's gains) in the in-process SIL, then draws the paper's figures 2-11.
#   tools/run-paper.sh [OUT_DIR]        (default build/paper)
# Leaves OUT_DIR/log.csv, OUT_DIR/summary.json and OUT_DIR/fig*.png, and prints the summary table.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/deps.sh
windhover_install_deps paper

out=${1:-build/paper}
build=build/host-release
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target windhover-sim
"$build/sil/sim/windhover-sim" --scenario paper --out "$out"
/usr/bin/python3 tools/plot_figures.py "$out"
