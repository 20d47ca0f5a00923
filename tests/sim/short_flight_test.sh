#!/usr/bin/env bash
# A flight shorter than its scenario's settling time has no metrics: windhover-sim and
# windhover-sil-report (on a pair of node logs) write them as null in summary.json, say why in
# summary.json ("metrics_absent"), in the printed table and on stderr, and exit 0.
#
#   short_flight_test.sh BUILD_DIR
set -eu -o pipefail
build=$(cd "$1" && pwd)
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
data="$root/tests/cli/data"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/windhover-short-flight.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

check() {  # check NAME DIR: summary.json, stdout and stderr of the run in DIR
  python3 - "$1" "$2" <<'PY'
import json, os, sys
name, d = sys.argv[1], sys.argv[2]
s = json.load(open(os.path.join(d, "summary.json")))
out, err = open(os.path.join(d, "stdout")).read(), open(os.path.join(d, "stderr")).read()
problems = []
for key in ("position_rms_error_m", "saturated_fraction", "tilt_limited_fraction"):
    if s[key] is not None:
        problems.append(f"{key} = {s[key]!r}, expected null")
for group in ("rms_error", "max_abs_error", "dob_rms_error"):
    problems += [f"{group}.{k} = {v!r}, expected null" for k, v in s[group].items() if v is not None]
problems += [f"control_total_variation.{k} = {v!r}" for k, v in s["control_total_variation"].items()
             if k != "unit" and v is not None]
if s.get("metric_samples") != 0 or s["settle_s"] != 5.0:
    problems.append(f"metric_samples {s.get('metric_samples')}, settle_s {s['settle_s']}: expected 0 and 5")
why = "no step at or after settle_s = 5 s"
if why not in s.get("metrics_absent", ""):
    problems.append(f"metrics_absent = {s.get('metrics_absent')!r}")
if "no metrics (null in summary.json): " + why not in out or "position RMS" in out:
    problems.append("the printed table does not say why it has no metrics:\n" + out)
if "no metrics: " + why not in err:
    problems.append("stderr does not say it: " + err)
if problems:
    print(f"FAIL {name}:\n  " + "\n  ".join(problems))
    sys.exit(1)
print(f"ok   {name}: {s['metrics_absent']}")
PY
}

mkdir "$tmp/sim"
"$build/sil/sim/windhover-sim" --scenario hover --duration-s 0.2 --rate-hz 400 --out "$tmp/sim/out" \
  >"$tmp/sim/stdout" 2>"$tmp/sim/stderr" || { status=$?; cat "$tmp/sim/stderr"; echo "FAIL windhover-sim: exit $status"; exit 1; }
cp "$tmp/sim/out/summary.json" "$tmp/sim/"
check windhover-sim "$tmp/sim"

# Three steps of both nodes' logs (0.02 s of a hover).
mkdir "$tmp/report"
"$build/sil/can/windhover-sil-report" --plant-log "$data/plant_log.csv" --fc-log "$data/fc_log_short_flight.csv" \
  --out "$tmp/report/out" --scenario hover --airframe iris --gains iris --rate-hz 100 \
  >"$tmp/report/stdout" 2>"$tmp/report/stderr" ||
  { status=$?; cat "$tmp/report/stderr"; echo "FAIL windhover-sil-report: exit $status"; exit 1; }
cp "$tmp/report/out/summary.json" "$tmp/report/"
check windhover-sil-report "$tmp/report"
