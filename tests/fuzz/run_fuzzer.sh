#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded number of inputs (a ctest of label fuzz).
#   run_fuzzer.sh BINARY SEED_DIR WORK_DIR RUNS SEED MAX_LEN
# The seeds in SEED_DIR (in the repository) are only read; new inputs, crash reproducers and the
# log go to WORK_DIR, which starts empty. Exit status: libFuzzer's (0 when nothing was found).
set -u -o pipefail
bin=$1 seeds=$2 work=$3 runs=$4 seed=$5 max_len=$6
[ -x "$bin" ] || { echo "run_fuzzer.sh: $bin is not built (cmake --build BUILD --target windhover_fuzzers)"; exit 2; }
[ -d "$seeds" ] || { echo "run_fuzzer.sh: no seed folder $seeds"; exit 2; }
rm -rf "$work"
mkdir -p "$work/corpus"
# ASan: abort on the first report so libFuzzer saves the input; no leak check at exit of a
# target that keeps static state on purpose. UBSan: a report is an error (built with
# -fno-sanitize-recover=undefined); print the stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
start=$(date +%s.%N)
"$bin" -runs="$runs" -seed="$seed" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/corpus" "$seeds" >"$work/log.txt" 2>&1
status=$?
end=$(date +%s.%N)
grep -E "^(#[0-9]+ +DONE|Done|stat::number_of_executed_units|stat::peak_rss_mb)" "$work/log.txt"
awk -v a="$start" -v b="$end" -v n="$(basename "$bin")" 'BEGIN {printf "%s: %.1f s\n", n, b - a}'
if [ $status -ne 0 ]; then
  tail -n 60 "$work/log.txt"
  ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* 2>/dev/null | sed 's/^/reproducer: /'
  echo "replay with: $bin FILE"
fi
exit $status
