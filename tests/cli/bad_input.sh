#!/usr/bin/env bash
# Table-driven bad-input test of every Windhover program.
#
#   bad_input.sh BUILD_DIR TABLE.tsv
#
# Each row of TABLE (tab-separated; '#' starts a comment line) is one run:
#   program   a name below (sim, fc, plant, report, compare, candump, jitter, canping, dsdl, param, pilot, replay,
#             faultbridge, sil-flight, vcan-run, plot, param-reference, stage-times, board-figures,
#             sil-bench, sil-bench-doc, bench-table) or 'sh' (ARGS is a shell command line)
#   args      shell words ('-' for none); leading NAME=VALUE words set the environment
#   exit      the expected exit status
#   message   a fixed string the program's stderr (or stdout) must contain
#   check     '-', or 'absent': the path @OUT@ must not exist afterwards (nothing half-written),
#             or 'absent=PATH' for another path
# Substitutions in args, message and check: @OUT@ a fresh path of this row that does not exist
# yet, @TMP@ a scratch folder of this run, @DATA@ tests/cli/data, @BUILD@, @ROOT@, and in message
# @NOCAN@: what opening a CAN interface that is not there says on this machine ("this kernel has
# no CAN support" where the kernel has none, "interface does not exist" where it has).
# Every run must also print no crash signature (terminate called, Traceback, Aborted, AddressSanitizer,
# runtime error:, Segmentation fault) and write its message to stderr, not only to stdout.
set -u -o pipefail
build=$(cd "$1" && pwd)
table=$2
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
data="$root/tests/cli/data"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/windhover-bad-input.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

declare -A bin=(
  [sim]=$build/sil/sim/windhover-sim
  [fc]=$build/boards/linux/windhover-fc
  [plant]=$build/sil/can/windhover-plant
  [report]=$build/sil/can/windhover-sil-report
  [compare]=$build/sil/compare/windhover-compare
  [candump]=$build/tools/candump/windhover-candump
  [dsdl]=$build/tools/candump/windhover-dsdl-signature
  [jitter]=$build/tools/jitter/windhover-jitter
  [canping]=$build/tools/canping/windhover-canping
  [faultbridge]=$build/tools/faultbridge/windhover-faultbridge
  [param]=$build/tools/param/windhover-param
  [param-reference]=$build/tools/param-reference/windhover-param-reference
  [pilot]=$build/tools/pilot/windhover-pilot
  [replay]=$build/tools/replay/windhover-replay
  [sil-flight]=$root/tools/sil-flight
  [vcan-run]=$root/tools/vcan-run
  [plot]=$root/tools/plot_figures.py
  [stage-times]=$root/tools/stage-times
  [board-figures]=$root/tools/board-figures
  [sil-bench]=$root/tools/sil-bench
  [sil-bench-doc]=$root/tools/sil_bench_doc.py
  [bench-table]=$root/tools/bench-table
)

# What SocketCAN says here for an interface that does not exist.
if python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)' 2>/dev/null; then
  nocan="interface does not exist"
else
  nocan="this kernel has no CAN support"
fi

rows=0 failures=0
n=0
while IFS=$'\t' read -r program args expected message check || [ -n "${program:-}" ]; do
  [[ -z "$program" || "$program" == \#* ]] && continue
  n=$((n + 1))
  out="$tmp/out$n"
  subst() {
    local s=$1
    s=${s//@OUT@/$out}
    s=${s//@TMP@/$tmp}
    s=${s//@DATA@/$data}
    s=${s//@BUILD@/$build}
    s=${s//@ROOT@/$root}
    s=${s//@NOCAN@/$nocan}
    printf '%s' "$s"
  }
  [ "$args" = - ] && args=""
  args=$(subst "$args")
  message=$(subst "$message")
  check=$(subst "${check:--}")
  eval "words=($args)"
  envs=()
  while ((${#words[@]})) && [[ "${words[0]}" =~ ^[A-Z_][A-Z0-9_]*= ]]; do
    envs+=("${words[0]}")
    words=("${words[@]:1}")
  done
  if [ "$program" = sh ]; then
    cmd=(bash -c "$args")
  else
    exe=${bin[$program]:-}
    [ -n "$exe" ] || { echo "row $n: unknown program '$program'"; failures=$((failures + 1)); continue; }
    [ -x "$exe" ] || { echo "row $n: $exe is not built"; failures=$((failures + 1)); continue; }
    cmd=("$exe" "${words[@]}")
  fi
  rows=$((rows + 1))
  (cd "$tmp" && env "${envs[@]}" timeout 120 "${cmd[@]}" </dev/null >"$tmp/stdout" 2>"$tmp/stderr")
  status=$?
  problem=""
  if [ "$status" != "$expected" ]; then
    problem="exit status $status, expected $expected"
  elif ! grep -qF -- "$message" "$tmp/stderr"; then
    problem="stderr lacks '$message'"
  elif grep -qE "terminate called|Traceback|Aborted|AddressSanitizer|runtime error:|Segmentation fault" \
      "$tmp/stderr" "$tmp/stdout"; then
    problem="crash signature in the output"
  fi
  case "$check" in
    -|"") ;;
    absent) [ -e "$out" ] && problem="${problem:+$problem; }$out was created ($(ls -A "$out" 2>/dev/null | head -3 | tr '\n' ' '))" ;;
    absent=*) p=${check#absent=}; [ -e "$p" ] && problem="${problem:+$problem; }$p was created" ;;
    *) problem="${problem:+$problem; }unknown check '$check'" ;;
  esac
  if [ -n "$problem" ]; then
    failures=$((failures + 1))
    echo "FAIL row $n: $program ${words[*]}"
    echo "  $problem"
    sed 's/^/  stderr| /' "$tmp/stderr" | head -n 8
  else
    printf 'ok   %-12s %-3s %s\n' "$program" "$status" "$(head -c 110 "$tmp/stderr" | head -n 1)"
  fi
  rm -rf "$out" "$tmp/stdout" "$tmp/stderr"
done <"$table"

echo "$rows runs, $failures failed"
((rows > 0)) || { echo "no rows in $table"; exit 1; }
((failures == 0))
