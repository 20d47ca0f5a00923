#!/usr/bin/env bash
# Fault-injection SIL tests (ctest label vcan): windhover-fc on vcan0, windhover-plant on
# vcan1, windhover-faultbridge between them injecting seeded faults, real SocketCAN inside
# tools/vcan-run (user-mode Linux or a qemu guest where the kernel has no CAN), can-utils' cangen
# for spoofing and babbling. One case = one tools/vcan-run (one guest boot), several flights.
#
#   faults_test.sh BUILD_DIR CASE     CASE: loss | corrupt | silence | spoof | babble | restart | signals
#
# Every flight is hover on iris at 400 Hz. Lockstep flights (deterministic: one plant step per
# RawCommand) give the controller --plant-timeout-ms 20 (inside an emulated kernel its stall plus
# 50 ms, below), so that a lost state or command costs it one period (it steps on with the last
# state, as in real time) instead of a second. Real-time flights inside an emulated kernel allow
# 100 periods (250 ms) of state age (its stalls, below).
# Each flight's figures (tests/faults/flight_figures.py) are printed; with WINDHOVER_FAULTS_KEEP=DIR
# they are kept there with what the case measured on the bus (keep, below): tools/faults-table
# makes docs/faults.md's table from them.
set -u -o pipefail
build=$(cd "$1" && pwd)
case=$2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"

if [ -z "${WINDHOVER_VCAN_RUN:-}" ] && [ "$case" = signals ]; then
  # First from here: tools/sil-flight runs itself inside tools/vcan-run, and a SIGINT to it must
  # still reach the nodes inside as a clean stop (its stop file), not kill the virtual machine.
  if "$root/tools/vcan-run" --providers >/dev/null 2>&1; then
    outer=$(mktemp -d "${TMPDIR:-/tmp}/windhover-faults-outer.XXXXXX")
    # (env --default-signal: a background job of a script starts with SIGINT ignored, which bash
    # cannot trap; a terminal's Ctrl-C reaches a foreground sil-flight with SIGINT as it is.)
    env --default-signal=INT "$root/tools/sil-flight" --build "$build" --scenario hover --rate-hz 400 --duration-s 30 --out "$outer/flight" \
      --no-plots >"$outer/sil-flight.txt" 2>&1 &
    pid=$!
    sleep 12  # the guest boots (3 to 7 s), the lockstep flight gets going
    kill -INT "$pid"
    wait "$pid"
    status=$?
    grep -q '"interrupted": true' "$outer/flight/summary.json" 2>/dev/null && [ $status = 130 ] ||
      { cat "$outer/sil-flight.txt"; echo "FAIL: sil-flight through vcan-run after SIGINT: exit $status, summary:"; \
        cat "$outer/flight/summary.json" 2>/dev/null | head -5; echo "(files kept in $outer)"; exit 1; }
    echo "[outer] sil-flight (inside vcan-run) after SIGINT: exit $status, summary interrupted, $(grep -c . "$outer/flight/fc_log.csv") controller rows"
    rm -rf "$outer"
  fi
fi
if [ -z "${WINDHOVER_VCAN_RUN:-}" ]; then
  "$root/tools/vcan-run" --iface vcan0 --iface vcan1 --timeout 900 -- "$0" "$@"
  status=$?
  if [ $status -eq 125 ] && [ "${CI:-}" != true ]; then
    echo "no CAN bus on this machine, skipped (under CI=true this fails)"; exit 77
  fi
  exit $status
fi

out=$(mktemp -d "${TMPDIR:-/tmp}/windhover-faults-$case.XXXXXX")
# WINDHOVER_FAULTS_FULL=1: also the flights that only add figures (5 % and 30 % state loss,
# duplicates and reordering apart); docs/faults.md's table comes from a full run.
full=${WINDHOVER_FAULTS_FULL:-}
# Debian's own interpreter: a version manager's shim (pyenv) costs seconds per start in a guest.
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
fail() { echo "FAIL: $*"; echo "(files kept in $out)"; exit 1; }
# keep FLIGHT FILE: with WINDHOVER_FAULTS_KEEP=DIR, FILE (NAME.EXT) is kept as DIR/CASE.FLIGHT.NAME.EXT.
keep() {
  [ -n "${WINDHOVER_FAULTS_KEEP:-}" ] || return 0
  mkdir -p "$WINDHOVER_FAULTS_KEEP" && cp "$2" "$WINDHOVER_FAULTS_KEEP/$case.$1.$(basename "$2")"
}
plant_bin=$build/sil/can/windhover-plant
fc_bin=$build/boards/linux/windhover-fc
bridge_bin=$build/tools/faultbridge/windhover-faultbridge
for x in "$plant_bin" "$fc_bin" "$bridge_bin" "$build/sil/can/windhover-sil-report"; do
  [ -x "$x" ] || fail "$x is not built"
done
command -v cangen >/dev/null && command -v candump >/dev/null || fail "can-utils missing (apt-get install -y can-utils)"

# The CAN ids bus_latency.py reads: VehicleState from the plant (priority 8, node 20) and
# ArmingStatus from the controller (priority 16, node 10).
state_can_id=0851B514 arming_can_id=10044C0A
# fly NAME MODE DURATION_S BRIDGE_ARGS FC_ARGS [PLANT_ARGS [DURING]]
#   The bus log (candump on vcan0) keeps what bus_latency.py reads: the plant's states and the
#   controller's ArmingStatus (the kernel filters for candump; bus_log_filter=",ID:MASK..."
#   chooses others). Inside an emulated kernel every frame candump writes costs the nodes CPU,
#   and candump loses frames when it falls behind (tests/faults/bus_latency.py).
#   MODE lockstep or realtime; BRIDGE_ARGS 'none': no bridge, both nodes on vcan0. DURING: a
#   function run in the background once both nodes are up (it sees $plant_pid, $fc_pid, $d).
#   The plant flies DURATION_S; the controller runs until the plant is done, then gets SIGINT.
fly() {
  local name=$1 mode=$2 duration=$3 bridge=$4 fc_args=$5 plant_args=${6:-} during=${7:-}
  d=$out/$name
  mkdir -p "$d"
  local plant_iface=vcan1 bridge_pid="" during_pid="" candump_pid
  # shellcheck disable=SC2086
  candump -L "vcan0${bus_log_filter-,${state_can_id}:1FFFFFFF,${arming_can_id}:1FFFFFFF}" >"$d/bus0.log" 2>/dev/null &
  candump_pid=$!
  if [ "$bridge" = none ]; then
    plant_iface=vcan0
  else
    # shellcheck disable=SC2086
    "$bridge_bin" --a vcan0 --b vcan1 --stats "$d/bridge.json" --events "$d/events.txt" $bridge 2>"$d/bridge.txt" &
    bridge_pid=$!
  fi
  sleep 0.3
  local lock=() timing=(--stale-limit-periods "$realtime_stale_periods")
  if [ "$mode" = lockstep ]; then
    lock=(--lockstep)
    timing=(--plant-timeout-ms "$lockstep_timeout_ms")
  fi
  local start end
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  ${plant_chrt:-} "$plant_bin" --iface "$plant_iface" --scenario hover --rate-hz 400 --duration-s "$duration" --seed 1 \
    --log "$d/plant_log.csv" "${lock[@]}" $plant_args 2>"$d/plant.txt" &
  plant_pid=$!
  # shellcheck disable=SC2086
  "$fc_bin" --iface vcan0 --rate-hz 400 --telemetry-every 0 --log "$d/fc_log.csv" "${lock[@]}" "${timing[@]}" \
    $fc_args 2>"$d/fc.txt" &
  fc_pid=$!
  if [ -n "$during" ]; then
    "$during" &
    during_pid=$!
  fi
  wait "$plant_pid"
  plant_status=$?
  [ -n "$during_pid" ] && wait "$during_pid"
  wait "$plant_pid" 2>/dev/null  # a DURING that restarted the plant leaves its last pid here
  end=$(date +%s.%N)
  kill -INT "$fc_pid" 2>/dev/null
  wait "$fc_pid"
  fc_status=$?
  [ -n "$bridge_pid" ] && { kill -INT "$bridge_pid"; wait "$bridge_pid"; }
  sleep 0.2
  kill -INT "$candump_pid" 2>/dev/null
  wait "$candump_pid" 2>/dev/null
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}')
  if [ "$(wc -l <"$d/fc_log.csv")" -gt 1 ]; then
    "$build/sil/can/windhover-sil-report" --plant-log "$d/plant_log.csv" --fc-log "$d/fc_log.csv" --out "$d" \
      --scenario hover --airframe iris --gains iris --rate-hz 400 --mode "$mode" --wall-time-s "$wall" \
      >"$d/report.txt" 2>&1
  fi
  "$py" "$here/flight_figures.py" "$d" >"$d/figures.json" || fail "$name: the figures cannot be read"
  "$py" - "$d/figures.json" "$name" "$wall" "$bridge" <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))
fc, pl, s = f["fc"], f["plant"], f.get("summary", {})
rej = ", ".join(f"{v} {k}" for k, v in sorted(fc["rx_rejected"].items())) or "none"
print(f"[{sys.argv[2]}] wall {sys.argv[3]} s; bridge: {sys.argv[4]}")
print(f"  fc: {fc['steps']} steps, mode {fc['mode']} {fc['failsafe_reason']}, failsafes {fc['failsafes']}, "
      f"states {fc['states']}, repeated {fc['repeated']}, rejected {fc['rejected']}, untrusted {fc['untrusted']}, "
      f"overruns {fc['overruns']}, exec p99/max {fc['exec_p99_us']}/{fc['exec_max_us']} us; rx rejected: {rej}")
print(f"  plant: {pl['steps']} steps, RawCommand {pl['raw_commands']}, untrusted {pl['untrusted']}, "
      f"command timeouts {pl['command_timeouts']}, rx rejected {pl['rx_rejected']}, max throttle "
      f"{f['plant_log']['max_throttle']:.3f}; fc log last seq {f['fc_log']['last_seq']}, plant log last seq "
      f"{f['plant_log']['last_seq']}")
if s:
    t = f.get("tracking", {"position_rms_m": float("nan"), "max_error_m": float("nan")})
    print(f"  flight: position RMS {t['position_rms_m']:.4f} m, max error {t['max_error_m']:.4f} m (after 1.5 s), "
          f"diverged {s['diverged']}, joined {s['joined_steps']}/{s['plant_steps']}, steps without a new command "
          f"{s['held_steps']}, longest without one {f.get('longest_hold_ms', float('nan')):.1f} ms")
if "bridge" in f:
    for k in ("a2b", "b2a"):
        b = f["bridge"][k]
        c = b["corrupted"]
        print(f"  bridge {k}: {b['received']} in, {b['lost']} lost ({b['transfers_lost']} transfers, "
              f"{b['bursts']} bursts), {b['duplicated']} duplicated, {b['reordered']} reordered, corrupted "
              f"{c['payload']}/{c['toggle']}/{c['truncate']}/{c['tid']} payload/toggle/truncate/tid")
PY
  keep "$name" "$d/figures.json"
}

# check FIGURES_NAME 'python expression over f (the figures)' 'what it means'
check() {
  "$py" - "$out/$1/figures.json" "$2" <<'PY' || fail "$1: $3"
import json, sys
f = json.load(open(sys.argv[1]))
fc, pl, s, log, plog = f["fc"], f["plant"], f.get("summary", {}), f["fc_log"], f["plant_log"]
br, t = f.get("bridge", {}), f.get("tracking", {})
ok = eval(sys.argv[2])
if not ok:
    print("  figures:", json.dumps({k: f[k] for k in f if k not in ("plant_log",)})[:1500])
sys.exit(0 if ok else 1)
PY
}

# Real-time flights: inside an emulated kernel a node now and then stalls, which on the wall clock
# looks like a late state or a late reaction. Measured in these flights on an idle machine:
#   - user-mode Linux (five processes on its one host thread): stalls of 10 to 50 ms, and now and
#     then one past 100 ms in which the bridge's socket overflowed (2150 frames dropped) and a
#     flight with 100 ms of allowed state age failed safe before its fault began (2 of 4 runs);
#     failsafe latencies 6 to 41 ms past the stale limit;
#   - qemu under TCG: a code path's first run is translated first, and the failsafe path runs once
#     per flight: latencies up to 132 ms past the stale limit (1 of 2 runs), 1.5 ms in the other.
# So inside either the fault flights allow 100 periods (250 ms) of state age, and the failsafe
# latency may exceed the stale limit by 15 ms plus the provider's measured stall (UML 50 ms, qemu
# 150 ms). Natively these flights allow 12 periods and 15 ms. The firmware's default of 3 periods
# is what every lockstep flight here flies with (the controller waits for each state, so no stall
# makes it stale), and what tools/sil-flight uses natively.
realtime_stale_periods=12 stall_ms=0
emulated=""  # set inside an emulated kernel (tools/vcan-run's uml or qemu)
case "$WINDHOVER_VCAN_RUN" in
  uml) realtime_stale_periods=100 stall_ms=50 emulated=uml ;;
  qemu) realtime_stale_periods=100 stall_ms=150 emulated=qemu ;;
esac
# Lockstep flights: the controller waits this long for the plant's next state before it takes the
# state for lost and steps on with the held one. A state that is only late (a stall of the
# emulated kernel, or of the host under it) but taken for lost makes the controller send one
# command too many, and the two nodes step out of phase: the flight diverges. Measured with 20 ms
# inside qemu on a loaded host: duplicate_reorder failed safe at step 191 of 1439 (its plant did
# not answer within 4 x 20 ms). So the wait is the provider's measured stall plus 50 ms
# (natively 20 ms). Each lost state or command then costs that much wall time, not a result.
lockstep_timeout_ms=$((stall_ms > 0 ? stall_ms + 50 : 20))
stale_ms=$(awk -v p=$realtime_stale_periods 'BEGIN {print p * 2.5}')
latency_min_ms=$(awk -v s="$stale_ms" 'BEGIN {print s - 1}')
latency_max_ms=$(awk -v s="$stale_ms" -v j="$stall_ms" 'BEGIN {print s + 15 + j}')
if [ -n "${WINDHOVER_FAULTS_KEEP:-}" ]; then
  mkdir -p "$WINDHOVER_FAULTS_KEEP"
  printf '{"provider": "%s", "realtime_stale_ms": %s, "lockstep_timeout_ms": %s, "full": %s}\n' \
    "${WINDHOVER_VCAN_RUN:-native}" "$stale_ms" "$lockstep_timeout_ms" "$([ -n "$full" ] && echo true || echo false)" \
    >"$WINDHOVER_FAULTS_KEEP/$case.meta.json"
fi

# The state sequence number of the controller's last flown step (its log's last row).
last_flown_sequence() { "$py" -c 'import json, sys; print(json.load(open(sys.argv[1]))["fc_log"]["last_seq"])' "$1"; }

# The flight reached the plant's end with the controller flying: its last flown state is within a
# few steps of the plant's last (failsafe is final, and the controller logs only flown steps), so
# it did not fail safe on the way. (It does fail safe after the plant has stopped, before its
# SIGINT arrives: that one failsafe at the end is not the flight's.)
completed='log["last_seq"] >= plog["last_seq"] - 5 and not s["diverged"] and fc["failsafes"] <= 1'
whole_logs='log["partial_lines"] == 0 and plog["partial_lines"] == 0'

case "$case" in
  loss)
    # Random loss of the state messages (plant -> controller, whole transfers) and of every frame,
    # and a burst: the controller flies on through isolated losses (each one is a held command
    # for one period) and fails safe after 4 states in a row are lost (stale limit: 3 periods).
    fly clean lockstep 3.5 "--seed 1" ""
    check clean "$completed and $whole_logs and t['position_rms_m'] < 0.05 and br['b2a']['lost'] == 0" \
      "through a clean bridge the flight must be the usual one"
    for pct in $([ -n "$full" ] && echo 5) 10; do
      fly "state_loss_$pct" lockstep 3.5 "--seed 2 --dir b2a --dtid 20917 --per-transfer --loss $pct" ""
      check "state_loss_$pct" "$completed and t['position_rms_m'] < 0.10" \
        "$pct % state message loss: the controller must fly on within 0.10 m RMS"
      check "state_loss_$pct" "abs(br['b2a']['transfers_lost'] - $pct / 100 * 1400) < 0.4 * $pct / 100 * 1400 + 10 and fc['repeated'] >= br['b2a']['transfers_lost']" \
        "$pct %: the bridge must drop about that share and the controller count each as a repeated state"
    done
    if [ -n "$full" ]; then
      fly state_loss_30 lockstep 3 "--seed 2 --dir b2a --dtid 20917 --per-transfer --loss 30" ""
      check state_loss_30 "fc['failsafes'] == 1 and fc['failsafe_reason'] == 'state stale' and plog['max_throttle'] > 0" \
        "30 % state loss: 4 losses in a row come within the flight, the controller must fail safe (state stale)"
    fi
    fly frame_loss_1 lockstep 3.5 "--seed 3 --loss 1" ""
    check frame_loss_1 "$completed and t['position_rms_m'] < 0.10 and fc['rx_rejected'].get('bad_crc', 0) + fc['rx_rejected'].get('missing_frame', 0) > 0" \
      "1 % loss of every frame both ways: broken transfers are rejected (CRC, missing frames) and the flight goes on"
    # Bursts: 3 states lost in a row are the most the stale limit (3 periods) rides out; a burst
    # of 4 fails safe.
    # (At least 100 ms of patience here: a late frame taken for a lost one would make a burst of 3
    # look like 4.)
    fly burst_3 lockstep 3.5 "--seed 4 --dir b2a --dtid 20917 --per-transfer --burst 1 --burst-length 3" \
      "--plant-timeout-ms $((lockstep_timeout_ms > 100 ? lockstep_timeout_ms : 100))"
    check burst_3 "$completed and br['b2a']['bursts'] > 5" "bursts of 3 lost states must not fail safe"
    # The bridge's window is on its wall clock, and every lost state costs the controller one wait
    # (lockstep_timeout_ms): the window lasts four waits and 300 ms, so that it holds a whole burst.
    burst_stop_s=$(awk -v t="$lockstep_timeout_ms" 'BEGIN {printf "%.3f", 2 + (4 * t + 300) / 1000}')
    fly burst_4 lockstep 3.5 "--seed 4 --dir b2a --dtid 20917 --per-transfer --start-s 2 --stop-s $burst_stop_s --burst 100 --burst-length 4" ""
    check burst_4 "fc['failsafes'] == 1 and fc['failsafe_reason'] == 'state stale' and log['last_seq'] < plog['last_seq'] - 100" \
      "a burst of 4 lost states must fail safe"
    ;;
  corrupt)
    # Duplicated, reordered and corrupted frames, both ways: the receivers reject the damaged
    # transfers by their documented kinds (toggle, transfer id, CRC, missing frames), nothing
    # damaged is decoded, and the flight goes on.
    if [ -n "$full" ]; then
      fly duplicate lockstep 3.5 "--seed 5 --duplicate 5" ""
      check duplicate "$completed and t['position_rms_m'] < 0.05 and fc['rx_rejected'].get('bad_toggle', 0) > 0 and fc['undecodable'] == 0" \
        "5 % duplicated frames: a repeated continuation is dropped (bad_toggle) and its transfer completes"
      fly reorder lockstep 3.5 "--seed 6 --reorder 1" ""
      check reorder "$completed and t['position_rms_m'] < 0.10 and fc['undecodable'] == 0 and sum(fc['rx_rejected'].values()) > 0" \
        "1 % reordered frames: the broken transfers are rejected, the flight goes on"
    fi
    fly duplicate_reorder lockstep 3.5 "--seed 5 --duplicate 5 --reorder 1" ""
    check duplicate_reorder "$completed and t['position_rms_m'] < 0.10 and fc['undecodable'] == 0 and fc['rx_rejected'].get('bad_toggle', 0) > 0 and br['b2a']['duplicated'] > 0 and br['b2a']['reordered'] > 0" \
      "5 % duplicated and 1 % reordered frames: the damaged transfers are rejected, the flight goes on"
    fly corrupt lockstep 3.5 "--seed 7 --corrupt 1" ""
    check corrupt "$completed and t['position_rms_m'] < 0.10 and fc['undecodable'] == 0 and all(fc['rx_rejected'].get(k, 0) > 0 for k in ('bad_crc', 'bad_toggle', 'wrong_transfer_id'))" \
      "1 % corrupted frames of every kind: caught as bad_crc, bad_toggle and wrong_transfer_id"
    # The commands are single-frame transfers, which have no transfer CRC (docs/dronecan.md): a truncated
    # one reaches the ESCs with fewer channels (counted short), a flipped payload bit as a wrong
    # value, each for one period. Classic CAN's own frame CRC catches both on a real bus.
    fly corrupt_commands lockstep 3.5 "--seed 8 --dir a2b --dtid 1030 --corrupt 5 --corrupt-kinds truncate,payload" ""
    check corrupt_commands "$completed and pl['short_commands'] > 0 and t['position_rms_m'] < 0.10" \
      "5 % corrupted RawCommand: applied for one period each (short commands counted), the flight goes on"
    ;;
  silence)
    # Real time. The plant's side goes silent (everything plant -> controller dropped for 0.5 s):
    # the controller must fail safe within its stale limit plus one period and the scheduling
    # jitter; it stays in failsafe after the bus comes back (only a disarm leaves it) and the ESCs
    # stop. A gap shorter than the stale limit is ridden out.
    gap_end_s=$(awk -v ms="$stale_ms" 'BEGIN {printf "%.3f", 2 + 0.4 * ms / 1000}')
    fly short_gap realtime 3.5 "--seed 9 --dir b2a --start-s 2 --stop-s $gap_end_s --loss 100" ""
    check short_gap "$completed" "a gap of 40 % of the stale limit must not fail safe"
    fly silence realtime 4 "--seed 9 --dir b2a --start-s 2 --stop-s 2.5 --loss 100" ""
    check silence "fc['failsafes'] == 1 and fc['failsafe_reason'] == 'state stale' and fc['mode'] == 'failsafe' and plog['last_running_t_s'] < plog['end_t_s'] - 1.0" \
      "0.5 s of silence: failsafe (state stale), and the ESCs stop for good"
    # The stale limit after the last state's first frame (its end frame is up to 0.5 ms later on
    # the bus), detected at the next step (2.5 ms), plus the scheduling jitter (up to 10 ms).
    "$py" "$here/bus_latency.py" failsafe "$out/silence/bus0.log" "$latency_min_ms" "$latency_max_ms" \
      --sequence "$(last_flown_sequence "$out/silence/figures.json")" >"$out/silence/latency.txt" ||
      { cat "$out/silence/latency.txt"; fail "failsafe latency"; }
    cat "$out/silence/latency.txt"
    keep silence "$out/silence/latency.txt"
    # Commands lost instead: the ESCs stop on their own after 100 ms (esc timeout) and run again
    # when commands come back; the controller cannot see that its commands are lost.
    fly command_silence realtime 4 "--seed 9 --dir a2b --start-s 2 --stop-s 2.3 --loss 100" ""
    check command_silence "$completed and pl['command_timeouts'] >= 1" \
      "0.3 s without commands: the ESCs time out (counted), the controller stays armed"
    # Delay and jitter on the state: invisible to the stale check (the state carries no source
    # time, it is stamped when its first frame arrives), they only add latency to the loop.
    # The bridge then wakes up for nearly every frame (each has its own release time), and inside
    # UML every one of those system calls costs tens of microseconds of its one CPU: a plant at
    # normal priority was starved to a quarter of real time (measured: 1400 steps in 13 s, and the
    # flight failed in 2 of 5 runs). The plant runs SCHED_FIFO here, below the controller, as a
    # simulator in real time must keep its own clock (measured: 5 of 5 runs pass, 1.8-2.5 cm RMS).
    # Its bus log keeps only the ArmingStatus (nothing reads it; every frame candump writes costs
    # the nodes CPU).
    bus_log_filter=",${arming_can_id}:1FFFFFFF" plant_chrt="chrt -f 60" fly delay realtime 3.5 "--seed 10 --dir b2a --delay-ms 4 --jitter-ms 2" ""
    # Judged on what the bridge did only when nothing else left the vehicle without a new command
    # for longer than the delay margin: inside user-mode Linux a node now and then stalls for 30
    # to 40 ms (the controller's period error, measured), and 40 ms without a new command on top of
    # the 4 to 6 ms delay set off an attitude oscillation that grew until the flight's end (CI-like
    # run: 0.69 m RMS). windhover-sim --delay-steps at 400 Hz with --noise measures the margin on
    # its own: 8 periods (20 ms) of delay fly as with none (3.2 cm RMS), 12 diverge. Every flight
    # must complete; the tracking bound holds when the longest hold is within that margin.
    check delay "$completed" "4 ms + 0..2 ms delay of the state: the controller flies on"
    if "$py" -c 'import json, sys; sys.exit(json.load(open(sys.argv[1]))["longest_hold_ms"] > 20.0)' "$out/delay/figures.json"; then
      check delay "t['position_rms_m'] < 0.10" \
        "4 ms + 0..2 ms delay of the state, no hold longer than the 20 ms delay margin: the controller tracks within 0.10 m RMS"
    else
      echo "  (delay: tracking not judged: the vehicle was left for more than the 20 ms delay margin without a new command," \
        "which is the emulated kernel's stall, not the bridge's delay)"
    fi
    ;;
  spoof)
    # A third node sends well-formed commands and telemetry from node 11 (not trusted) at 200 Hz.
    # Control experiment first: the same spoofer as node 10 (the controller's id; none running)
    # does drive the ESCs, so the frames are good and the test can fail.
    # The spoofers start before the flight and wait for its go (spoof.py --wait-for), so that
    # their interpreter's start-up does not eat into it.
    spoofers=()
    spoof() {  # SOURCE KIND RATE SECONDS COUNT_NAME
      "$py" "$here/spoof.py" vcan0 "$1" "$2" "$3" "$4" --wait-for "$out/go.$5" --count-file "$out/$5.count" \
        >/dev/null &
      spoofers+=("$5")
    }
    go() {  # the DURING hook: release the spoofers, wait until they are done
      sleep 0.5
      for name in "${spoofers[@]}"; do touch "$out/go.$name"; done
      for name in "${spoofers[@]}"; do
        for _ in $(seq 1 200); do [ -s "$out/$name.count" ] && break; sleep 0.1; done
      done
    }
    sent() { local n=0 name; for name in "$@"; do n=$((n + $(cat "$out/$name.count"))); done; echo $n; }
    ready() {  # until every spoofer has started and bound its socket
      for name in "${spoofers[@]}"; do
        for _ in $(seq 1 300); do [ -e "$out/go.$name.ready" ] && break; sleep 0.1; done
      done
      sleep 0.5
    }

    spoofers=()
    spoof 10 armed 50 2 ctl_armed
    spoof 10 rawcommand 200 2 ctl_raw
    ready
    fly control_experiment realtime 2 none "--no-arm --node-id 12" "--arm-timeout-s 4" go
    check control_experiment "plog['max_throttle'] > 0.9" \
      "a RawCommand + ArmingStatus from node 10 must drive the plant's ESCs (otherwise the spoof frames are bad)"

    spoofers=()
    spoof 11 armed 50 2 armed
    spoof 11 rawcommand 200 2 raw
    ready
    fly commands_from_11 realtime 2 none "--no-arm" "--arm-timeout-s 4" go
    n=$(sent armed raw)
    echo "$n" >"$out/commands_from_11/sent.txt" && keep commands_from_11 "$out/commands_from_11/sent.txt"
    check commands_from_11 "plog['max_throttle'] == 0.0 and pl['untrusted'] >= $n and pl['stopped'].startswith('the controller never armed')" \
      "RawCommand and ArmingStatus from node 11 must be counted untrusted ($n sent) and never move a motor"

    spoofers=()
    spoof 11 state 200 2.5 state
    spoof 11 escstatus 200 2.5 esc
    ready
    fly telemetry_from_11 lockstep 3.5 none "" "" go  # lockstep: two spoofers on one CPU make real time in UML unreliable
    n=$(sent state esc)
    echo "$n" >"$out/telemetry_from_11/sent.txt" && keep telemetry_from_11 "$out/telemetry_from_11/sent.txt"
    check telemetry_from_11 "$completed and fc['untrusted'] == $n and t['max_error_m'] < 0.3" \
      "VehicleState (2 m off, tilted) and esc.Status from node 11 must be counted untrusted ($n sent) and ignored"
    ;;
  babble)
    # A babbling node floods the controller's bus with random extended frames (cangen). Natively
    # and in user-mode Linux with no gap: more than a saturated 1 Mbit/s CAN bus carries (about
    # 7,700 extended 8-byte frames/s); what the kernel achieves is printed. (Two cangen without a
    # gap saturate UML's kernel itself, which delays every process, the controller's included.)
    # Under qemu's TCG the guest's kernel cannot carry such a flood to four sockets: measured with
    # no gap, 4,000 to 17,000 frames/s, of which the controller got 28,400 of 43,660 with its
    # loop's period error at 19 ms p99 (SCHED_FIFO 80, so the frames' delivery in the guest's
    # kernel is what took its CPU), and candump kept 5,000 lines. There the babbler sends bursts of
    # 8 frames each millisecond it gets (1,600 to 6,600 frames/s measured): still a frame every
    # period and more for the controller to throw away, which is what this case is about.
    # The bus log keeps only the two nodes' frames (source ids 10 and 20; the kernel filters for
    # candump, so the flood does not cost it): the failsafe latency is read from it.
    babble_gap=(-g 0) babble_frames=30000
    [ "$emulated" = qemu ] && babble_gap=(-g 1 -c 8) babble_frames=10000
    bus_log_filter=",0000000A:0000007F,00000014:0000007F"
    babble() {
      sleep 1
      local t0 t1
      t0=$(date +%s.%N)
      cangen vcan0 -e "${babble_gap[@]}" -I r -L 8 -D r -n "$babble_frames" 2>/dev/null
      t1=$(date +%s.%N)
      awk -v n="$babble_frames" -v a="$t0" -v b="$t1" 'BEGIN {printf "  babbler: %d frames in %.2f s = %.0f frames/s\n", n, b - a, n / (b - a)}' |
        tee "$d/babbler.txt"
      keep babble "$d/babbler.txt"
    }
    fly babble realtime 4 none "" "" babble
    plant_chrt=""
    # Lockstep, and the plant stops (end of its flight) while a babbler keeps the bus busy: the
    # controller must still notice that no state comes (its lockstep wait must time out although
    # frames keep arriving) and fail safe, instead of waiting for the babbler to stop.
    babble_on() {
      cangen vcan0 -e "${babble_gap[@]}" -I r -L 8 -D r -n 150000 2>/dev/null &
      echo $! >"$d/babbler.pid"
    }
    fly lockstep_babble lockstep 2 none "" "" babble_on
    check lockstep_babble "$completed and sum(fc['rx_rejected'].values()) > 5000" \
      "lockstep under the flood: the flight must complete"
    # The controller fails safe at the 4th missing state (stale limit 3 periods), each a wait of
    # lockstep_timeout_ms, plus up to 420 ms for the flood (natively 80 + 420 = 500 ms).
    babble_latency_max_ms=$((4 * lockstep_timeout_ms + 420))
    "$py" "$here/bus_latency.py" failsafe "$out/lockstep_babble/bus0.log" 0 "$babble_latency_max_ms" \
      >"$out/lockstep_babble/latency.txt" ||
      { cat "$out/lockstep_babble/latency.txt"; fail "lockstep_babble: the controller did not fail safe within $babble_latency_max_ms ms of the plant's last state while the bus was flooded"; }
    cat "$out/lockstep_babble/latency.txt"
    keep lockstep_babble "$out/lockstep_babble/latency.txt"
    kill "$(cat "$out/lockstep_babble/babbler.pid")" 2>/dev/null
    check babble "sum(fc['rx_rejected'].values()) >= $((babble_frames * 29 / 30)) and fc['exec_p99_us'] < 2500 and fc['can_rx_overflow'] < 1000" \
      "under a flood of random frames the controller's own step stays within its period (p99) and it counts every junk frame"
    if [ -n "$emulated" ]; then
      # Inside an emulated kernel the flood also costs the plant and the kernel their time, so
      # whether this real-time flight completes depends on its scheduling (measured in UML: about
      # half the runs); the lockstep flight above is the one that must complete.
      echo "  ($emulated: flight completed: $("$py" -c "import json,sys; f=json.load(open(sys.argv[1])); print(f['fc_log']['last_seq'] >= f['plant_log']['last_seq'] - 5)" "$out/babble/figures.json"))"
    else
      check babble "$completed and fc['overruns'] < 0.02 * fc['steps']" "natively the flight must complete under the flood"
    fi
    ;;
  restart)
    # The plant killed (SIGKILL) mid-flight and started again; then the controller killed and
    # started again. Real time, both nodes on vcan0.
    d=$out/plant_restart
    mkdir -p "$d"
    candump -L "vcan0,${state_can_id}:1FFFFFFF,${arming_can_id}:1FFFFFFF" >"$d/bus0.log" 2>/dev/null &
    candump_pid=$!
    "$plant_bin" --iface vcan0 --scenario hover --rate-hz 400 --duration-s 20 --log "$d/plant1_log.csv" 2>"$d/plant1.txt" &
    plant_pid=$!
    "$fc_bin" --iface vcan0 --rate-hz 400 --telemetry-every 0 --stale-limit-periods "$realtime_stale_periods" \
      --log "$d/fc_log.csv" 2>"$d/fc.txt" &
    fc_pid=$!
    sleep 4
    kill -KILL "$plant_pid"
    wait "$plant_pid" 2>/dev/null
    sleep 0.5
    "$plant_bin" --iface vcan0 --scenario hover --rate-hz 400 --duration-s 3 --arm-timeout-s 2 --log "$d/plant_log.csv" \
      2>"$d/plant.txt"
    kill -INT "$fc_pid"
    wait "$fc_pid"
    kill -INT "$candump_pid"
    wait "$candump_pid" 2>/dev/null
    "$py" "$here/flight_figures.py" "$d" >"$d/figures.json" || fail "plant_restart: the figures cannot be read"
    "$py" - "$d/plant1_log.csv" <<'PY' >"$d/killed.txt" || { cat "$d/killed.txt"; fail "plant_restart: the killed plant's log must hold whole rows up to the last"; }
import csv, sys
text = open(sys.argv[1]).read()
rows = list(csv.reader(text.splitlines()))
# SIGKILL may cut the write in progress (its last row); every row before it is whole, and the
# rows reach to within one flush (512 rows, 1.3 s) of the kill at 4 s.
whole = rows[:-1] if not text.endswith("\n") else rows
assert all(len(r) == len(rows[0]) for r in whole), "a partial line before the end"
assert len(whole) - 1 >= 512, f"only {len(whole) - 1} rows on disk"
print(f"  killed plant's log: {len(whole) - 1} whole rows{'' if text.endswith(chr(10)) else ' and a cut last one'}")
PY
    cat "$d/killed.txt"
    keep plant_restart "$d/killed.txt"
    check plant_restart "fc['failsafes'] == 1 and fc['failsafe_reason'] == 'state stale' and fc['mode'] == 'failsafe' and plog['max_throttle'] == 0.0 and pl['stopped'].startswith('the controller never armed')" \
      "plant killed: the controller fails safe and stays there; the restarted plant's ESCs are never armed"
    "$py" "$here/bus_latency.py" failsafe "$d/bus0.log" "$latency_min_ms" "$latency_max_ms" \
      --sequence "$(last_flown_sequence "$d/figures.json")" >"$d/latency.txt" ||
      { cat "$d/latency.txt"; fail "plant_restart: failsafe latency"; }
    cat "$d/latency.txt"
    keep plant_restart "$d/latency.txt"
    keep plant_restart "$d/figures.json"
    echo "[plant_restart] $(grep 'exit after' "$d/fc.txt"); restarted plant: $(grep -o 'stopped: [^;]*' "$d/plant.txt")"

    d=$out/fc_restart
    mkdir -p "$d"
    "$plant_bin" --iface vcan0 --scenario hover --rate-hz 400 --duration-s 8 --log "$d/plant_log.csv" 2>"$d/plant.txt" &
    plant_pid=$!
    "$fc_bin" --iface vcan0 --rate-hz 400 --telemetry-every 0 --stale-limit-periods "$realtime_stale_periods" \
      --log "$d/fc1_log.csv" 2>"$d/fc1.txt" &
    fc_pid=$!
    sleep 3
    kill -KILL "$fc_pid"
    wait "$fc_pid" 2>/dev/null
    sleep 0.3
    "$fc_bin" --iface vcan0 --rate-hz 400 --telemetry-every 0 --stale-limit-periods "$realtime_stale_periods" \
      --log "$d/fc_log.csv" 2>"$d/fc.txt" &
    fc_pid=$!
    wait "$plant_pid"
    kill -INT "$fc_pid"
    wait "$fc_pid"
    "$py" "$here/flight_figures.py" "$d" >"$d/figures.json" || fail "fc_restart: the figures cannot be read"
    # The hold is read off the plant's log (its step times) while the ESC timeout runs on the wall
    # clock, so a node that stalls around the kill (inside an emulated kernel: up to 30 ms, see
    # realtime_stale_periods; measured once 117.5 ms in CI-like runs) lengthens it; natively 10 ms.
    hold_max_s=$([ -n "$emulated" ] && echo 0.135 || echo 0.11)
    "$py" "$here/esc_hold.py" "$d/plant_log.csv" "$hold_max_s" >"$d/hold.txt" ||
      { cat "$d/hold.txt"; fail "fc_restart: the ESCs must hold the last command for their 100 ms timeout, then stop"; }
    cat "$d/hold.txt"
    keep fc_restart "$d/hold.txt"
    keep fc_restart "$d/figures.json"
    # The restarted controller finds the vehicle falling: its first command would ask for more
    # than 1.5 x the weight, so it refuses to arm (safety.hpp), and keeps refusing.
    check fc_restart "pl['command_timeouts'] >= 1 and fc['states'] > 0 and fc['mode'] == 'disarmed' and fc['arm_refusals'] > 0" \
      "controller killed: the ESCs time out; the restarted controller refuses to arm into the falling vehicle"
    # Every refusal has its reason counted: a step on a repeated state refuses for "no fresh
    # state" in between, so the last reason alone says little.
    grep -Eq "arm refusals by reason:.* thrust demand too high [1-9]" "$d/fc.txt" ||
      fail "fc_restart: no arm request was refused for the thrust demand: $(grep 'arm refusals by reason' "$d/fc.txt")"
    echo "[fc_restart] restarted controller: $(grep 'exit after' "$d/fc.txt"); $(grep 'safety:' "$d/fc.txt")"
    ;;
  signals)
    # SIGTERM and SIGINT in the middle of a (lockstep) flight: tools/sil-flight stops both nodes,
    # their logs end on whole lines, the report is written and says interrupted, the status is
    # 143 / 130.
    for sig in TERM INT; do
      d=$out/sil_flight_$sig
      env --default-signal=INT "$root/tools/sil-flight" --build "$build" --scenario hover --rate-hz 400 --duration-s 30 --out "$d" \
        --no-plots >"$out/sil_flight_$sig.txt" 2>&1 &
      pid=$!
      # Mid-flight: once the controller has logged 600 rows (1.5 s of flight), whatever the guest's
      # speed (a fixed 6 s gave 263 rows once under qemu's TCG on a loaded host); a check every
      # 0.5 s costs a guest little.
      for _ in $(seq 1 240); do
        [ "$(cat "$d/fc_log.csv" 2>/dev/null | wc -l)" -gt 600 ] && break
        sleep 0.5
      done
      kill -s "$sig" "$pid"
      wait "$pid"
      status=$?
      expected=$([ $sig = TERM ] && echo 143 || echo 130)
      [ "$status" = "$expected" ] || { cat "$out/sil_flight_$sig.txt"; fail "sil-flight after SIG$sig exited $status, expected $expected"; }
      "$py" "$here/flight_figures.py" "$d" >"$d/figures.json" || fail "SIG$sig: the figures cannot be read"
      check "sil_flight_$sig" "$whole_logs and s['interrupted'] is True and log['rows'] > 400 and s['joined_steps'] > 400" \
        "SIG$sig: whole-line logs and an interrupted summary"
      echo "[sil_flight_$sig] exit $status; $(grep -c . "$d/fc_log.csv") controller rows, $(grep 'exit after' "$d/fc.txt")"
      echo "$status" >"$d/exit.txt" && keep "sil_flight_$sig" "$d/exit.txt"
    done
    # The plant alone gets SIGTERM mid-flight: it ends its loop, closes its log whole and prints its
    # exit line; the controller, left without state, fails safe.
    # (fly signals the controller once its DURING hook is done: the hook waits out the controller's
    # four lockstep waits for a state, and 500 ms, so that it has failed safe by then.)
    term_plant() { sleep 4; kill -TERM "$plant_pid"; sleep "$(awk -v t="$lockstep_timeout_ms" 'BEGIN {print (4 * t + 500) / 1000}')"; }
    fly plant_sigterm lockstep 30 none "" "" term_plant
    check plant_sigterm "$whole_logs and plog['rows'] > 200 and plog['rows'] < 12000 and fc['failsafes'] == 1" \
      "SIGTERM to the plant: its log must end on a whole line, its exit line printed (the figures read it)"
    ;;
  *) echo "unknown case '$case'"; exit 2 ;;
esac
echo "PASS: $case"
rm -rf "$out"
