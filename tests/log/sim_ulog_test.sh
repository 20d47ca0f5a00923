#!/usr/bin/env bash
# windhover-sim's log.ulg read by @foxglove/ulog (check_ulog.mjs): every row of log.csv as one
# message of windhover_sim_step with equal values, the flight's information and its parameters.
# Two flights: hover on the truth at the default log rate, and on the estimate at the full
# 1 kHz control rate (10,000 rows through the file sink's ring).
# Usage: sim_ulog_test.sh PATH/TO/windhover-sim NPM_PREFIX
set -u
sim=$1
export WINDHOVER_NPM_PREFIX=$2
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d "${TMPDIR:-/tmp}/windhover_sim_ulog.XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$sim" --scenario hover --duration-s 6 --out "$dir/truth" >"$dir/truth.txt" 2>&1 || fail "windhover-sim: $(cat "$dir/truth.txt")"
grep -qF "$dir/truth/log.ulg" "$dir/truth.txt" || fail "windhover-sim does not say it wrote log.ulg: $(cat "$dir/truth.txt")"
node "$here/check_ulog.mjs" "$dir/truth/log.ulg" windhover_sim_step "$dir/truth/log.csv" \
  --info sys_name=Windhover --info scenario=hover --info state_source=truth --info airframe=iris \
  --min-params 191 --param loop.rate_hz=1000 || fail "the truth flight's log.ulg"

"$sim" --scenario hover --duration-s 10 --state-source estimate --log-rate-hz 1000 --out "$dir/estimate" >"$dir/estimate.txt" 2>&1 ||
  fail "windhover-sim on the estimate: $(cat "$dir/estimate.txt")"
rows=$(($(wc -l <"$dir/estimate/log.csv") - 1))
[ "$rows" -ge 9990 ] || fail "the estimate flight logged $rows rows, expected 10,000 at 1 kHz for 10 s"
node "$here/check_ulog.mjs" "$dir/estimate/log.ulg" windhover_sim_step "$dir/estimate/log.csv" \
  --info state_source=estimate --min-params 191 || fail "the estimate flight's log.ulg"

# The project's own reader (tools/ulog/ulog2csv) gives log.csv back, value for value as float32,
# and tools/plot_figures.py draws the paper's figures from what it gives.
mkdir -p "$dir/fromulog"
"$here/../../tools/ulog/ulog2csv" "$dir/truth/log.ulg" --out "$dir/fromulog/log.csv" || fail "ulog2csv"
python3 - "$dir/truth/log.csv" "$dir/fromulog/log.csv" <<'PY' || fail "ulog2csv's CSV differs from log.csv"
import csv, struct, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
f32 = lambda x: struct.unpack("<f", struct.pack("<f", float(x)))[0]
assert a[0] == b[0], "columns differ"
assert len(a) == len(b), f"{len(a)} rows against {len(b)}"
for n, (ra, rb) in enumerate(zip(a[1:], b[1:]), 2):
    assert ra[0] == rb[0], f"line {n}: t_s {ra[0]} against {rb[0]}"
    for c, (x, y) in enumerate(zip(ra[1:], rb[1:]), 1):
        assert f32(x) == f32(y) or (x == y == "nan"), f"line {n}, {a[0][c]}: {x} against {y}"
PY
"$here/../../tools/plot_figures.py" "$dir/fromulog" >"$dir/plot.txt" 2>&1 || fail "plot_figures.py on the converted log: $(cat "$dir/plot.txt")"
[ -s "$dir/fromulog/fig06_roll.png" ] || fail "plot_figures.py drew no fig06_roll.png from the converted log"

# No log, no log.ulg.
"$sim" --scenario hover --duration-s 1 --log-rate-hz 0 --out "$dir/none" >/dev/null 2>&1 || fail "windhover-sim --log-rate-hz 0"
[ ! -e "$dir/none/log.ulg" ] || fail "--log-rate-hz 0 wrote log.ulg"
echo "sim_ulog_test: all checks passed"
