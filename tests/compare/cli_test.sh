#!/bin/sh
# windhover-compare as a program: usage errors exit with 2 and name the option, a tiny campaign
# writes its files, and two shards merged by the program equal the unsharded run byte for byte.
# Usage: cli_test.sh PATH/TO/windhover-compare
set -u
bin=$1
dir=$(mktemp -d "${TMPDIR:-/tmp}/windhover_compare_cli.XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

expect_usage_error() {  # expected message fragment, then the arguments
  fragment=$1
  shift
  "$bin" "$@" >"$dir/out" 2>"$dir/err"
  status=$?
  [ "$status" -eq 2 ] || fail "'$*' exited with $status, expected 2"
  grep -qF -- "$fragment" "$dir/err" || fail "'$*' printed '$(cat "$dir/err")', expected '$fragment'"
}

expect_usage_error "--runs: 'many' is not an integer" --out "$dir/x" --runs many
expect_usage_error "allowed: asmc-dob, asmc, smc, smc-bl, pid" --out "$dir/x" --controllers lqr
expect_usage_error "--out DIR is required" --runs 2
expect_usage_error "airframe 'nope' not found" --out "$dir/x" --airframes nope --no-plots
"$bin" --help >/dev/null || fail "--help"

small="--scenarios step,hover --airframes os4 --rates 400 --controllers pid,asmc-dob --duration-s 5.5 --runs 2 --no-plots --no-progress"
# shellcheck disable=SC2086
"$bin" --out "$dir/whole" $small >"$dir/whole.txt" 2>&1 || fail "whole run: $(cat "$dir/whole.txt")"
grep -qF "| scenario | airframe | rate (Hz) | pid | asmc-dob |" "$dir/whole.txt" || fail "no table printed"
for i in 0 1; do
  # shellcheck disable=SC2086
  "$bin" --out "$dir/s$i" $small --shard "$i/2" --jobs 1 >/dev/null 2>&1 || fail "shard $i"
done
"$bin" merge --out "$dir/merged" "$dir/s1" "$dir/s0" --no-plots >/dev/null 2>&1 || fail "merge"
for f in results.csv summary.csv table.md campaign.json; do
  cmp -s "$dir/whole/$f" "$dir/merged/$f" || fail "merged $f differs from the unsharded run"
done
expect_usage_error "merge: shards missing: 1/2" merge --out "$dir/m" "$dir/s0"

# On the estimate: the same program, every flight on the on-board estimator; it says so.
expect_usage_error "--sensors indoor applies to flights on the estimate" --out "$dir/x" --sensors indoor
# shellcheck disable=SC2086
"$bin" --out "$dir/est" $small --state-source estimate --sensors indoor >"$dir/est.txt" 2>&1 ||
  fail "estimate run: $(cat "$dir/est.txt")"
grep -qF "on the estimate (indoor sensors)" "$dir/est/table.md" || fail "table.md does not say it flew on the estimate"
grep -qF '"state_source": "estimate"' "$dir/est/campaign.json" || fail "campaign.json lacks the state source"
grep -qF ',estimate,indoor,' "$dir/est/results.csv" || fail "results.csv lacks the state source"
echo "compare_cli: all checks passed"
