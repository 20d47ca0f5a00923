#!/usr/bin/env bash
# A campaign on a real cluster engine: a one-node Slurm brought up here (tools/campaign/slurm-local:
# Debian's slurmctld, slurmd and munged), the campaign submitted as a job array with a dependent
# merge job (tools/campaign/windhover-campaign --engine slurm), and the merged files byte for byte
# those of one windhover-compare run on this machine; the same with GNU parallel; a shard that
# fails makes the campaign fail and name the shard. The daemons are stopped however the test ends.
# Usage: cluster_campaign_test.sh PATH/TO/windhover-compare
set -u
compare=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
campaign=$root/tools/campaign/windhover-campaign
slurm_local=$root/tools/campaign/slurm-local
dir=$(mktemp -d "${TMPDIR:-/tmp}/windhover_cluster.XXXXXX")
fail() {
  echo "FAIL: $*"
  exit 1
}

if [ "$(id -u)" -ne 0 ]; then
  # slurmd starts jobs as their users and munged must own its key: only root can bring them up.
  echo "SKIP: a local Slurm needs root (CI runs as root); run as root to test the Slurm path"
  exit 77
fi
for p in slurmctld slurmd munged sbatch parallel; do
  command -v "$p" >/dev/null || fail "$p not found: apt-get install -y slurm-wlm munge parallel (tools/deps.sh tests does)"
done

cleanup() {
  "$slurm_local" down "$dir/cluster" >/dev/null 2>&1
  rm -rf "$dir"
}
trap cleanup EXIT

# A campaign small enough for a test and uneven over the shards: 6 flights in 4 shards.
small=(--scenarios step,hover --airframes os4 --rates 400 --controllers pid,asmc-dob --duration-s 5.5 --runs 2)
"$compare" --out "$dir/whole" "${small[@]}" --no-plots --no-progress >"$dir/whole.txt" 2>&1 ||
  fail "the single-machine run: $(cat "$dir/whole.txt")"

same_as_whole() {  # engine folder
  for f in results.csv summary.csv table.md campaign.json; do
    cmp -s "$dir/whole/$f" "$2/$f" || fail "$1: merged $f differs from the single-machine run"
  done
}

exports=$("$slurm_local" up "$dir/cluster" 2>&1) || fail "slurm-local up: $exports"
export SLURM_CONF=$dir/cluster/slurm.conf
[ "$exports" = "export SLURM_CONF=$SLURM_CONF" ] || fail "slurm-local up printed '$exports'"

"$campaign" --engine slurm --shards 4 --out "$dir/slurm" --compare "$compare" -- "${small[@]}" >"$dir/slurm.txt" 2>&1 ||
  fail "the Slurm campaign: $(cat "$dir/slurm.txt")"
grep -qE "submitted shards as job array [0-9]+ \(0-3\) and the merge as job [0-9]+" "$dir/slurm.txt" ||
  fail "no job array submitted: $(cat "$dir/slurm.txt")"
grep -qE "6 flights in 4 shards; [0-9.]+ CPU s in all \([0-9.]+ ms per flight\)" "$dir/slurm.txt" ||
  fail "no cost line: $(cat "$dir/slurm.txt")"
for i in 0 1 2 3; do
  # Slurm's own output file of each array task (--output=...-%a): the tasks ran under slurmd.
  [ -f "$dir/slurm/logs/slurm-shard-$i.txt" ] || fail "Slurm ran no array task $i"
done
same_as_whole slurm "$dir/slurm"

# A failing shard (an option the program refuses) cancels the merge; the campaign says which.
"$campaign" --engine slurm --shards 2 --out "$dir/bad" --compare "$compare" -- --runs many >"$dir/bad.txt" 2>&1
status=$?
[ $status -eq 1 ] || fail "a failing Slurm campaign exited with $status, expected 1: $(cat "$dir/bad.txt")"
grep -qF "shard 0 did not finish" "$dir/bad.txt" || fail "the failed shard is not named: $(cat "$dir/bad.txt")"
grep -qF -- "--runs: 'many' is not an integer" "$dir/bad.txt" || fail "the shard's error is not shown: $(cat "$dir/bad.txt")"
[ ! -f "$dir/bad/results.csv" ] || fail "a failed campaign wrote merged results"

"$slurm_local" down "$dir/cluster" || fail "slurm-local down"
for d in slurmd slurmctld munge/munged; do
  pid=$(cat "$dir/cluster/$d.pid" 2>/dev/null) || continue
  ! kill -0 "$pid" 2>/dev/null || fail "$d (pid $pid) still runs after slurm-local down"
done
unset SLURM_CONF

"$campaign" --engine parallel --shards 3 --out "$dir/parallel" --compare "$compare" -- "${small[@]}" >"$dir/parallel.txt" 2>&1 ||
  fail "the parallel campaign: $(cat "$dir/parallel.txt")"
same_as_whole parallel "$dir/parallel"
echo "cluster_campaign_test: all checks passed"
