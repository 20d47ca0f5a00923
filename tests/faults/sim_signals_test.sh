#!/usr/bin/env bash
# windhover-sim stopped by SIGINT and by SIGTERM in the middle of a run: it ends the run after the
# current step, log.csv is complete (every line whole, renamed from log.csv.partial), summary.json
# is written with "interrupted": true, and the status is 130 / 143 (128 + the signal).
#   sim_signals_test.sh PATH/TO/windhover-sim
set -u -o pipefail
sim=$1
dir=$(mktemp -d "${TMPDIR:-/tmp}/windhover-sim-signals.XXXXXX")
trap 'rm -rf "$dir"' EXIT
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
fail() { echo "FAIL: $*"; exit 1; }
for sig in INT TERM; do
  out=$dir/$sig
  "$sim" --scenario hover --duration-s 3600 --out "$out" >"$dir/$sig.txt" 2>&1 &
  pid=$!
  for _ in $(seq 1 100); do
    [ -s "$out/log.csv.partial" ] && break
    sleep 0.05
  done
  sleep 0.5
  kill -s "$sig" "$pid"
  wait "$pid"
  status=$?
  expected=$([ $sig = INT ] && echo 130 || echo 143)
  [ "$status" = "$expected" ] || fail "SIG$sig: exit status $status, expected $expected: $(cat "$dir/$sig.txt")"
  [ -e "$out/log.csv.partial" ] && fail "SIG$sig: log.csv.partial left behind"
  "$py" - "$out" "$sig" <<'PY' || fail "SIG$sig: incomplete files"
import csv, json, os, sys
out, sig = sys.argv[1], sys.argv[2]
text = open(os.path.join(out, "log.csv")).read()
rows = list(csv.reader(text.splitlines()))
assert text.endswith("\n"), "log.csv ends in the middle of a line"
assert all(len(r) == len(rows[0]) for r in rows), "a row with missing fields"
s = json.load(open(os.path.join(out, "summary.json")))
assert s["interrupted"] is True and s["interrupted_by"] == "SIG" + sig, s.get("interrupted")
assert 0 < s["interrupted_at_s"] < 3600 and s["steps"] > 0
last_t = float(rows[-1][0])
# The log (500 rows/s) reaches the step the run stopped at.
assert abs(last_t - s["interrupted_at_s"]) < 0.01, (last_t, s["interrupted_at_s"])
print(f"SIG{sig}: stopped at {s['interrupted_at_s']:.3f} s of flight, {len(rows) - 1} whole log rows, summary interrupted")
PY
done
echo "PASS"
