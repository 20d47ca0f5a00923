#!/usr/bin/env bash
# Bus tests of the SIL over a real vcan0 (ctest label vcan). Each case runs itself inside
# tools/vcan-run, which provides vcan0 natively or in an emulated kernel (user-mode Linux, qemu;
# WINDHOVER_VCAN_MODE forces one). A machine that can provide no bus skips (exit 77), except
# under CI=true, where that is a failure.
#
#   sil_bus_test.sh BUILD_DIR CASE      CASE: lockstep | estimate | estimate-outdoor | raw-rate | esc-stop | realtime | params
#                                             | plant-params | pilot | dna | fd
set -u -o pipefail
build=$1 case=$2
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
py=python3

# Checks that need no bus run on the host after the guest is done, on files the guest copies into
# WINDHOVER_SIL_KEEP (the guest's /tmp is the host's): the controller's and the plant's ULog files
# of the lockstep flight read by @foxglove/ulog, which is Node.js code better not run 50 times
# slower in an emulated CPU, and the controller's replayed by windhover-replay.
host_checks() {  # KEEP_DIR
  local keep=$1 reader="$build/npm-ulog-reader"
  "$root/tests/log/install_reader.sh" "$reader" || { echo "FAIL: cannot install the ULog reader"; return 1; }
  # The flight's transitions as logged text: armed at the first flown step (docs/ulog.md, "Logged text").
  WINDHOVER_NPM_PREFIX=$reader node "$root/tests/log/check_ulog.mjs" "$keep/fc_log.ulg" windhover_fc_step "$keep/fc_log.csv" \
    --time-column none --digits 7 --info sys_toolchain=windhover-fc --info clock=lockstep --min-params 191 \
    --text "5:armed@first" ||
    { echo "FAIL: the controller's fc_log.ulg does not read back as its fc_log.csv (files kept in $keep)"; return 1; }
  # The plant's side: every windhover_plant_step message one plant_log.csv row (seq, t_s, the
  # truth, the wrench, the disturbance, rotor speeds, throttle; doubles printed to 9 digits), the
  # run's information and the plant's parameters; tools/ulog/ulog2csv converts the topic back to
  # the CSV byte for byte, and every flown step sent four esc.Status.
  WINDHOVER_NPM_PREFIX=$reader node "$root/tests/log/check_ulog.mjs" "$keep/plant_log.ulg" windhover_plant_step \
    "$keep/plant_log.csv" --time-column none --digits 9 --info sys_toolchain=windhover-plant --info clock=lockstep \
    --info scenario=hover --param esc.status_rate_hz=50 --min-params 48 ||
    { echo "FAIL: the plant's plant_log.ulg does not read back as its plant_log.csv (files kept in $keep)"; return 1; }
  "$root/tools/ulog/ulog2csv" "$keep/plant_log.ulg" --topic windhover_plant_step --out "$keep/plant_from_ulog.csv" &&
    cmp "$keep/plant_log.csv" "$keep/plant_from_ulog.csv" ||
    { echo "FAIL: ulog2csv does not give plant_log.csv back from plant_log.ulg (files kept in $keep)"; return 1; }
  "$root/tools/ulog/ulog2csv" "$keep/plant_log.ulg" --list >"$keep/plant_topics.txt" || return 1
  python3 - "$keep/plant_topics.txt" <<'PY' || { echo "FAIL: the plant's topics (files kept in $keep)"; return 1; }
import re, sys
n = {m[1]: int(m[2]) for m in re.finditer(r"topic (\S+) \(msg_id \d+\): (\d+) messages", open(sys.argv[1]).read())}
steps = n["windhover_plant_step"]
assert steps >= 4790, n
assert n["windhover_plant_body_rate"] == steps and n["windhover_plant_esc"] == steps, n
assert n["windhover_plant_timing"] == steps - 1, n  # every loop turn; the first row is the state before any
assert n["windhover_plant_esc_status"] >= 4 * 4790, n  # four per flown step (lockstep: every step)
print("plant_log.ulg topics:", n)
PY
  # The flight's logged inputs fed back through this build's flight loop reproduce every logged
  # output bit for bit (docs/ulog.md, "Replay").
  "$build/tools/replay/windhover-replay" "$keep/fc_log.ulg" ||
    { echo "FAIL: the lockstep flight's fc_log.ulg does not replay bit-identically (files kept in $keep)"; return 1; }
}

if [ -z "${WINDHOVER_VCAN_RUN:-}" ]; then
  keep=""
  if [ "$case" = lockstep ]; then
    keep=$(mktemp -d /tmp/windhover-sil-keep.XXXXXX)
    export WINDHOVER_SIL_KEEP=$keep
  fi
  "$root/tools/vcan-run" --timeout 900 -- "$0" "$@"
  status=$?
  if [ $status -eq 125 ] && [ "${CI:-}" != true ]; then
    echo "no CAN bus on this machine, skipped (under CI=true this fails)"; exit 77
  fi
  if [ $status -eq 0 ] && [ -n "$keep" ]; then
    host_checks "$keep" || exit 1
  fi
  [ -z "$keep" ] || rm -rf "$keep"
  exit $status
fi

out=$(mktemp -d /tmp/windhover-sil-test.XXXXXX)
# Real time inside an emulated kernel (uml, qemu) allows 40 periods (100 ms) of state age before
# the controller fails safe, as tools/sil-flight does there (its comment says why); natively the
# firmware's default of 3 periods.
emulated_stale=()
case "$WINDHOVER_VCAN_RUN" in uml|qemu) emulated_stale=(--stale-limit-periods 40) ;; esac
fail() { echo "FAIL: $*"; echo "(files kept in $out)"; exit 1; }
json() { $py -c "import json,sys; d=json.load(open('$1')); print(eval('d' + sys.argv[1]))" "$2"; }
count_raw() {  # RawCommand frames from node 10 (CAN id 0x0704060A = prio 7, DTID 1030, source 10)
  grep -c " 0704060A#" "$1"
}

case "$case" in
  lockstep)
    # A closed-loop lockstep flight meets the core issue's hover bound, and agrees with the
    # in-process simulator flying the same scenario (tolerance in docs/sil.md).
    "$root/tools/sil-flight" --build "$build" --scenario hover --rate-hz 400 --duration-s 12 --out "$out" --no-plots \
      >"$out/sil-flight.txt" 2>&1 || { cat "$out/sil-flight.txt"; fail "sil-flight"; }
    "$build/sil/sim/windhover-sim" --scenario hover --rate-hz 400 --duration-s 12 --out "$out/sim" --log-rate-hz 0 >/dev/null \
      || fail "windhover-sim"
    $py - "$out/summary.json" "$out/sim/summary.json" <<'PY' || fail "summaries differ beyond the tolerance"
import json, sys
bus, sim = (json.load(open(p)) for p in sys.argv[1:3])
assert not bus["diverged"], "lockstep flight diverged"
assert bus["position_rms_error_m"] < 0.10, f"position RMS {bus['position_rms_error_m']} >= 0.10 m"
assert bus["sil"]["joined_steps"] >= 4790, bus["sil"]
# Tolerance: the bus carries body rates as float16 and rotor speeds as integer rpm (esc.Status);
# everything else is bit for bit what the simulator's controller reads. Measured differences of
# the RMS errors: at most 0.04 % on position and 1.2 % on attitude (docs/sil.md), so 5 %
# of each axis' own value catches a change in what crosses the bus. The floors (1e-7 m, 1e-8 rad)
# are a hundredth of the smallest RMS compared (yaw, 1.1e-6 rad), there for an axis that is zero.
for axis, floor in (("x_m", 1e-7), ("y_m", 1e-7), ("z_m", 1e-7),
                    ("roll_rad", 1e-8), ("pitch_rad", 1e-8), ("yaw_rad", 1e-8)):
    a, b = bus["rms_error"][axis], sim["rms_error"][axis]
    assert abs(a - b) <= floor + 0.05 * b, f"{axis}: bus {a} vs sim {b}: more than 5 % apart"
print("lockstep agrees with windhover-sim:", {k: (round(bus["rms_error"][k], 5), round(sim["rms_error"][k], 5)) for k in sim["rms_error"]})
PY
    # Every step's ESC telemetry reached the controller, the first one too (the plant sends it
    # again with the first state until the controller answers, however late it starts): without
    # it the first steps fly without rotor speeds, a different flight.
    node_line=$(grep -E "^  node: [0-9]+ states, [0-9]+ esc.Status" "$out/fc.txt") || fail "no node line in fc.txt"
    [[ "$node_line" =~ node:\ ([0-9]+)\ states,\ ([0-9]+)\ esc.Status ]] || fail "cannot read '$node_line'"
    states=${BASH_REMATCH[1]} escs=${BASH_REMATCH[2]}
    [ "$escs" -ge $((4 * states)) ] || fail "the controller got $escs esc.Status for $states states: less than 4 per step"
    ;;
  fd)
    # DroneCAN over CAN FD (docs/canfd.md): a lockstep hover with both nodes on --can-fd flies the
    # classic flight exactly. Every value crosses the bus in the same encoding either way (the
    # same float16s, the same int14 commands; only RawCommand's array gains a length prefix), and
    # lockstep makes both flights deterministic, so the tolerance is zero: the plant's and the
    # controller's logs are identical byte for byte. On FD VehicleState and esc.Status are one
    # frame each, and every frame candump recorded decodes.
    for mode in classic fd; do
      fd_opt=(); [ $mode = fd ] && fd_opt=(--can-fd)
      "$root/tools/sil-flight" --build "$build" --scenario hover --rate-hz 400 --duration-s 4 --out "$out/$mode" \
        --no-plots "${fd_opt[@]}" >"$out/$mode.txt" 2>&1 || { cat "$out/$mode.txt"; fail "sil-flight $mode"; }
    done
    # The plant's last row is the step after the controller's last command (sil-report joins one
    # step fewer): when the controller's exit reaches the plant is a race, not part of the flight.
    # (Files, not <(...): the emulated kernels have no /dev/fd.)
    for mode in classic fd; do sed '$d' "$out/$mode/plant_log.csv" >"$out/$mode/plant_flown.csv"; done
    cmp "$out/classic/plant_flown.csv" "$out/fd/plant_flown.csv" || fail "the plant's FD flight differs from the classic one"
    cmp "$out/classic/fc_log.csv" "$out/fd/fc_log.csv" || fail "the controller's FD flight differs from the classic one"
    rows=$(($(wc -l <"$out/fd/plant_log.csv") - 1))
    [ "$rows" -ge 1500 ] || fail "the FD flight logged $rows plant steps, expected at least 1500 (4 s at 400 Hz)"
    "$build/tools/candump/windhover-candump" "$out/fd/candump.log" >"$out/fd/decoded.txt" || fail "windhover-candump"
    $py - "$out/fd/candump.log" "$out/fd/decoded.txt" "$out/classic/candump.log" <<'PY' || fail "FD frames (see $out/fd/decoded.txt)"
import re, sys
fd_log, decoded, classic_log = (open(p).read() for p in sys.argv[1:4])
summary = decoded[decoded.index("summary:"):]
def count(name):
    return int(re.search(r"^\s*" + re.escape(name) + r": (\d+)", summary, re.M).group(1))
frames = int(re.search(r"frames (\d+)", summary).group(1))
fd_frames = fd_log.count("##")
assert frames > 0 and fd_frames == frames, f"{fd_frames} FD frames of {frames}: every node must send FD"
assert count("rejections") == 0, "rejected frames:\n" + summary
assert count("transfers that failed to decode") == 0, summary
assert "malformed 0" in summary, summary
assert count("unknown data types") == 0, summary
# One frame per transfer on FD: as many frames as transfers decoded (GetNodeInfo aside, none asked).
assert count("transfers decoded") == frames, f"{count('transfers decoded')} transfers in {frames} frames"
steps = count("windhover.VehicleState")
classic_frames = classic_log.count("\n")
print(f"fd: {frames} frames for {steps} VehicleState ({frames / steps:.2f} per step); "
      f"classic: {classic_frames} frames ({classic_frames / steps:.2f} per step)")
PY
    # --can-fd on an interface with the classic MTU (16; a new vcan has 72) is refused at start-up
    # with the command that fixes it (a timeout, should it start flying instead).
    { ip link add dev vcanclassic type vcan && ip link set vcanclassic mtu 16 && ip link set up vcanclassic; } ||
      fail "cannot create vcanclassic"
    msg=$(timeout 20 "$build/boards/linux/windhover-fc" --can-fd --iface vcanclassic --lockstep --duration-s 1 2>&1)
    status=$?
    [ $status -eq 2 ] && grep -q "not CAN FD capable" <<<"$msg" && grep -q "ip link set vcanclassic mtu 72" <<<"$msg" ||
      fail "windhover-fc --can-fd on a classic interface: exit $status, '$msg'"
    ip link del dev vcanclassic
    echo "fd: a classic interface is refused: $(grep -o 'not CAN FD capable[^.]*' <<<"$msg")"
    ;;
  estimate)
    # The controller flies on its own estimator over the bus (windhover-fc --state-source
    # estimate): the plant sends RawIMU every step, StaticPressure/StaticTemperature and
    # MagneticFieldStrength2 at 50 Hz and ExternalPose at 100 Hz (indoor profile), lockstep. It
    # must arm on its own (once the estimate is flyable: alignment and the first pose), fly the
    # figure-eight without a failsafe within the indoor goal (0.10 m RMS, docs/estimator.md
    # section 12), and every sensor message must decode with windhover-candump.
    "$root/tools/sil-flight" --build "$build" --scenario figure8 --rate-hz 400 --duration-s 10 --out "$out" --no-plots \
      --state-source estimate --sensors indoor >"$out/sil-flight.txt" 2>&1 || { cat "$out/sil-flight.txt"; fail "sil-flight"; }
    $py - "$out/summary.json" <<'PY' || fail "estimate flight out of bounds"
import json, sys
s = json.load(open(sys.argv[1]))
assert not s["diverged"], f"diverged: {s.get('diverged_reason')}"
assert s["state_source"] == "estimate", s["state_source"]
assert s["position_rms_error_m"] <= 0.10, f"position RMS {s['position_rms_error_m']} > 0.10 m"
assert s["sil"]["joined_steps"] >= 3990, s["sil"]
print("flown on the estimate over the bus: position RMS", round(s["position_rms_error_m"], 4), "m")
PY
    grep -q " 0 failsafes" "$out/fc.txt" || { cat "$out/fc.txt"; fail "the controller failed safe"; }
    grep -q "flying on the on-board estimate" "$out/fc.txt" || fail "windhover-fc did not fly on its estimate"
    "$build/tools/candump/windhover-candump" "$out/candump.log" >"$out/decoded.txt" || fail "windhover-candump"
    # (windhover-candump prints each transfer as "src=N TYPE tid=...", TYPE without "uavcan.equipment.")
    for t in ahrs.RawIMU air_data.StaticPressure air_data.StaticTemperature ahrs.MagneticFieldStrength2 \
             windhover.ExternalPose; do
      n=$(grep -c " $t tid=" "$out/decoded.txt")
      echo "$t: $n transfers decoded"
      [ "$n" -ge 400 ] || fail "only $n $t transfers decoded"
    done
    imu=$(grep -c " ahrs.RawIMU tid=" "$out/decoded.txt")
    [ "$imu" -ge 4000 ] || fail "RawIMU: $imu transfers for 4000 flown steps (one per plant step)"
    # The plant's ULog file has every sensor sample it sent (docs/ulog.md, "The plant's file"): one
    # IMU sample per loop turn, the others at their rates.
    "$root/tools/ulog/ulog2csv" "$out/plant_log.ulg" --list >"$out/plant_topics.txt" || fail "ulog2csv plant_log.ulg"
    $py - "$out/plant_topics.txt" "$imu" <<'PY' || fail "the plant's sensor topics"
import re, sys
n = {m[1]: int(m[2]) for m in re.finditer(r"topic (\S+) \(msg_id \d+\): (\d+) messages", open(sys.argv[1]).read())}
assert n["windhover_plant_imu"] == n["windhover_plant_timing"], n
assert n["windhover_plant_imu"] >= int(sys.argv[2]), n  # at least what windhover-candump decoded
for t in ("baro", "mag", "ext"):
    assert n[f"windhover_plant_{t}"] >= 400, n
print("plant_log.ulg sensor topics:", {k: v for k, v in n.items() if k.split("_")[-1] in ("imu", "baro", "mag", "gnss", "ext")})
PY
    ;;
  estimate-outdoor)
    # Outdoors on the estimate (GNSS Fix2 at 10 Hz, 110 ms late, with its wandering error): the
    # mission starts where the vehicle is at arming (windhover-fc --mission-frame arming, as
    # tools/sil-flight passes it outdoors), so the controller arms as soon as its estimate is
    # flyable (alignment and the first fix, about 1.3 s: 13 requests 100 ms apart measured), not
    # when the receiver's error happens to be small (the absolute frame: 290 refusals, 29 s, on
    # this seed). The truth is scored against the mission from the arming point: measured 0.82 m
    # RMS, most of it the receiver's vertical error wandering during the flight (docs/estimator.md
    # section 12).
    "$root/tools/sil-flight" --build "$build" --scenario hover --rate-hz 400 --duration-s 10 --out "$out" --no-plots \
      --state-source estimate --sensors outdoor >"$out/sil-flight.txt" 2>&1 || { cat "$out/sil-flight.txt"; fail "sil-flight"; }
    $py - "$out/summary.json" "$out/fc_log.csv" <<'PY' || fail "outdoor estimate flight out of bounds"
import csv, json, sys
s = json.load(open(sys.argv[1]))
assert not s["diverged"], f"diverged: {s.get('diverged_reason')}"
assert s["state_source"] == "estimate", s["state_source"]
assert s["position_rms_error_m"] <= 1.2, f"position RMS {s['position_rms_error_m']} > 1.2 m"
assert s["sil"]["joined_steps"] >= 3990, s["sil"]
offsets = {tuple(float(r[k]) for k in ("mission_offset_x_m", "mission_offset_y_m", "mission_offset_z_m"))
           for r in csv.DictReader(open(sys.argv[2]))}
assert len(offsets) == 1, f"the mission's origin moved during the flight: {sorted(offsets)[:4]}"
(off,) = offsets
assert max(abs(v) for v in off) > 0.05, f"mission offset {off}: the arming point was not taken from the estimate"
print("outdoor over the bus: position RMS", round(s["position_rms_error_m"], 3), "m; mission origin at", off)
PY
    grep -q " 0 failsafes" "$out/fc.txt" || { cat "$out/fc.txt"; fail "the controller failed safe"; }
    refusals=$(sed -n 's/.* \([0-9]*\) arm refusals.*/\1/p' "$out/fc.txt")
    echo "arm refusals before arming: $refusals"
    [ -n "$refusals" ] && [ "$refusals" -le 20 ] || fail "armed only after ${refusals:-?} refusals (> 20: 2 s)"
    "$build/tools/candump/windhover-candump" "$out/candump.log" >"$out/decoded.txt" || fail "windhover-candump"
    n=$(grep -c " gnss.Fix2 tid=" "$out/decoded.txt")
    echo "gnss.Fix2: $n transfers decoded"
    [ "$n" -ge 100 ] || fail "only $n Fix2 transfers decoded (10 Hz for 10 s of flight)"
    ;;
  raw-rate)
    # candump captures decodable RawCommand frames at the configured rate (real time, 400 Hz).
    "$root/tools/sil-flight" --build "$build" --realtime --scenario hover --rate-hz 400 --duration-s 4 --out "$out" --no-plots \
      >"$out/sil-flight.txt" 2>&1 || { cat "$out/sil-flight.txt"; fail "sil-flight"; }
    # The rate is the controller's, counted by the transfer ids (each RawCommand is one frame, its
    # tail byte's low 5 bits count mod 32): inside an emulated kernel candump now and then loses
    # frames (tests/faults/bus_latency.py), which a count of lines would take for a slow sender.
    n=$(count_raw "$out/candump.log")
    counted=$($py - "$out/candump.log" <<'PY'
import sys
times, sent, last = [], 0, None
for line in open(sys.argv[1]):
    parts = line.split()
    if len(parts) == 3 and parts[2].startswith("0704060A#"):
        tid = int(parts[2][-2:], 16) & 0x1F
        sent += 1 if last is None else (tid - last) % 32
        last = tid
        times.append(float(parts[0].strip("()")))
print(sent, times[-1] - times[0] if times else 0)
PY
)
    sent=${counted% *} span=${counted#* }
    rate=$(awk -v n="$sent" -v s="$span" 'BEGIN {printf "%.1f", (n-1)/s}')
    echo "RawCommand: $sent sent over $span s = $rate Hz ($n frames in candump's log)"
    awk -v r="$rate" 'BEGIN {exit !(r > 380 && r < 420)}' || fail "RawCommand rate $rate Hz, expected 400 +- 5%"
    decoded=$("$build/tools/candump/windhover-candump" "$out/candump.log" | grep -cE "RawCommand (tid=[0-9]+ )?cmd=\[")
    [ "$decoded" -ge "$n" ] || fail "only $decoded of $n RawCommand frames decoded"
    ;;
  esc-stop)
    # The simulated ESCs stop their motors when commands stop arriving (the controller is killed).
    b=$build
    "$b/sil/can/windhover-plant" --scenario hover --rate-hz 400 --duration-s 4 --log "$out/plant_log.csv" 2>"$out/plant.txt" &
    plant=$!
    "$b/boards/linux/windhover-fc" --rate-hz 400 --telemetry-every 0 "${emulated_stale[@]}" 2>"$out/fc.txt" &
    fc=$!
    sleep 2
    kill -KILL $fc
    wait $plant || fail "plant exited $?"
    # The hold is read off the plant's log (its step times) while the ESC timeout runs on the wall
    # clock, so a node that stalls around the kill lengthens it: inside an emulated kernel up to
    # 35 ms (tests/faults/faults_test.sh, restart, measures the same); natively one step.
    hold_max_s=$(case "$WINDHOVER_VCAN_RUN" in uml|qemu) echo 0.135 ;; *) echo 0.11 ;; esac)
    # The controller is killed 2 s after both nodes start; it must have flown until then.
    $py "$root/tests/faults/esc_hold.py" "$out/plant_log.csv" "$hold_max_s" --last-command-after-s 1.0 --rotors-stop ||
      fail "the motors did not stop in time"
    grep -q "command timeouts 1" "$out/plant.txt" || fail "the plant did not count the command timeout: $(tail -1 "$out/plant.txt")"
    ;;
  realtime)
    # A real-time flight of a few seconds: both nodes on the wall clock.
    "$root/tools/sil-flight" --build "$build" --realtime --scenario hover --rate-hz 400 --duration-s 8 --out "$out" --no-plots \
      >"$out/sil-flight.txt" 2>&1 || { cat "$out/sil-flight.txt"; fail "sil-flight"; }
    [ "$(json "$out/summary.json" '["diverged"]')" = False ] || fail "diverged"
    pos=$(json "$out/summary.json" '["position_rms_error_m"]')
    echo "real-time flight: position RMS $pos m"
    awk -v p="$pos" 'BEGIN {exit !(p < 0.15)}' || fail "position RMS $pos m"
    ;;
  params)
    # Parameters over the bus (docs/parameters.md): windhover-param sets a gain on windhover-fc
    # (disarmed: no plant, --no-arm), saves it to --param-file; windhover-fc is killed (-9) and
    # started again on the same file: the gain is in force. A value out of range is refused and
    # nothing changes; RestartNode re-executes windhover-fc, which comes back with the saved
    # value; every service transfer in the candump log decodes.
    b=$build
    param() { "$b/tools/param/windhover-param" --timeout-ms 1000 "$@"; }
    pf="$out/params.bin"
    (cd "$out" && exec candump -l -r 33554432 vcan0 2>"$out/candump.txt") &
    dump=$!
    sleep 0.5
    start_fc() { "$b/boards/linux/windhover-fc" --no-arm --telemetry-every 0 --param-file "$pf" "$@" 2>>"$out/fc.txt" & fc=$!; }
    wait_fc() {  # until it answers (GetNodeInfo is not needed: a get is enough)
      for _ in $(seq 1 50); do param get ctrl.roll.c1 >/dev/null 2>&1 && return 0; sleep 0.2; done
      cat "$out/fc.txt"; fail "windhover-fc does not answer"
    }
    start_fc; wait_fc
    default=$(param get ctrl.roll.c1) || fail "get"
    echo "before: $default"
    param set ctrl.roll.c1 12.5 >"$out/set.txt" 2>&1 || { cat "$out/set.txt"; fail "set"; }
    grep -q "^ctrl.roll.c1 = 12.5 " "$out/set.txt" || fail "set answered: $(cat "$out/set.txt")"
    param save || fail "save"
    [ -s "$pf" ] || fail "no parameter file after save"
    kill -KILL $fc; wait $fc 2>/dev/null
    start_fc; wait_fc
    param get ctrl.roll.c1 | grep -q "^ctrl.roll.c1 = 12.5 " || fail "after kill -9 and a new start: $(param get ctrl.roll.c1)"
    grep -q "parameters loaded from $pf: 191 parameters, 1 differ" "$out/fc.txt" || { cat "$out/fc.txt"; fail "load message"; }
    # The stored set overrides --rate-hz, and says so; the start-up line names the rate flown.
    kill -KILL $fc; wait $fc 2>/dev/null
    start_fc --rate-hz 500; wait_fc
    grep -q "loop.rate_hz = 400 Hz stored in $pf is flown, not --rate-hz 500 " "$out/fc.txt" ||
      { cat "$out/fc.txt"; fail "the stored rate's override was not reported"; }
    grep "windhover-fc: node .* on " "$out/fc.txt" | tail -n 1 | grep -q " at 400 Hz," || fail "start-up line: not the stored rate"
    # A bound shown as float32 (1e-6 goes out as 9.99999997e-07) is the bound when sent back.
    param set est.init_gyro_bias_std_rad_s 1e-6 >"$out/bound.txt" 2>&1 || { cat "$out/bound.txt"; fail "the minimum 1e-6 was refused"; }
    # Out of range: refused (exit 1), the answer shows the old value, nothing changes.
    param set ctrl.roll.c1 20000 >"$out/refused.txt" 2>&1 && fail "an out-of-range value was accepted"
    grep -q "refused ctrl.roll.c1 = 20000: it keeps 12.5 (allowed range \[0, 10000\]" "$out/refused.txt" ||
      fail "refusal message: $(cat "$out/refused.txt")"
    param get ctrl.roll.c1 | grep -q "^ctrl.roll.c1 = 12.5 " || fail "the refused set changed the value"
    param set ctrl.roll.c1 13 >/dev/null || fail "second set"
    param stats >"$out/stats.txt" || fail "stats"
    grep -qE "^can0 frames tx [1-9]" "$out/stats.txt" || fail "stats: $(cat "$out/stats.txt")"
    # RestartNode: the same process re-executes (same pid), the unsaved 13 is gone, the saved 12.5 back.
    param restart || fail "restart"
    sleep 1; wait_fc
    kill -0 $fc || fail "windhover-fc did not come back as the same process"
    grep -q "restarting (uavcan.protocol.RestartNode)" "$out/fc.txt" || fail "no restart in the log"
    param get ctrl.roll.c1 | grep -q "^ctrl.roll.c1 = 12.5 " || fail "after restart: $(param get ctrl.roll.c1)"
    param erase || fail "erase"
    [ ! -e "$pf" ] || fail "the file is still there after erase"
    n=$(param list 2>"$out/list.txt" | wc -l)
    [ "$n" -eq 191 ] || fail "list: $n parameters"
    kill -TERM $fc; wait $fc
    kill -INT $dump; wait $dump 2>/dev/null
    mv "$out"/candump-*.log "$out/candump.log"
    "$b/tools/candump/windhover-candump" "$out/candump.log" >"$out/decoded.txt" || fail "windhover-candump"
    for t in param.GetSet.Request param.GetSet.Response param.ExecuteOpcode.Request param.ExecuteOpcode.Response \
             RestartNode.Request RestartNode.Response GetTransportStats.Request GetTransportStats.Response; do
      k=$(grep -c " $t " "$out/decoded.txt")
      echo "$t: $k transfers decoded"
      [ "$k" -ge 1 ] || fail "no $t decoded"
    done
    ;;
  plant-params)
    # The plant node's parameters (docs/parameters.md, "The plant node's parameters"): windhover-param
    # lists them on node 20 (windhover-plant in real time, no controller: the vehicle is held),
    # sets an ESC setting the ESCs report (esc.ambient_K: with the motors stopped, esc.Status
    # carries it as the temperature) and a sensor rate that takes effect on restart, and saves
    # them to --param-file. The plant is killed (-9) and started again on the same file: both are
    # in force (the start-up log lists them; the first esc.Status says 310 K, not 298). Out of
    # range: refused, the old value kept. RestartNode re-executes it (same pid) with the saved
    # values; every service transfer in the candump log decodes.
    b=$build
    param() { "$b/tools/param/windhover-param" --node 20 --timeout-ms 1000 "$@"; }
    pf="$out/plant-params.bin"
    # Only service frames (bit 7 of the CAN id) and esc.Status (data type 1034): the held plant's
    # 400 Hz VehicleState would leave candump seconds behind inside an emulated kernel, and the
    # log would end before the last requests (measured: cut 4 s early inside user-mode Linux).
    (cd "$out" && exec candump -l -r 33554432 vcan0,00000080:00000080,00040A00:00FFFF80 2>"$out/candump.txt") &
    dump=$!
    sleep 0.5
    start_plant() {
      "$b/sil/can/windhover-plant" --scenario hover --rate-hz 400 --arm-timeout-s 600 --param-file "$pf" \
        2>>"$out/plant.txt" & plant=$!
    }
    wait_plant() {  # until it answers a get
      for _ in $(seq 1 50); do param get esc.ambient_K >/dev/null 2>&1 && return 0; sleep 0.2; done
      cat "$out/plant.txt"; fail "windhover-plant does not answer"
    }
    start_plant; wait_plant
    param list >"$out/list.txt" 2>"$out/list-err.txt" || fail "list"
    n=$(wc -l <"$out/list.txt")
    [ "$n" -eq 48 ] || fail "list: $n parameters"
    grep -q "^   0 sensor.imu.gyro_noise_density_rad_s_sqrt_hz = 4.88[67]" "$out/list.txt" || fail "list: $(head -1 "$out/list.txt")"
    grep -q "^  35 esc.command_timeout_us = 100000 (default 100000, range \[1000, 10000000\])" "$out/list.txt" ||
      fail "list: $(sed -n 36p "$out/list.txt")"
    param set esc.ambient_K 310 >"$out/set.txt" 2>&1 || { cat "$out/set.txt"; fail "set esc.ambient_K"; }
    grep -q "^esc.ambient_K = 310 (default 298.149994" "$out/set.txt" || fail "set answered: $(cat "$out/set.txt")"
    param set sensor.gnss.rate_hz 5 >/dev/null || fail "set sensor.gnss.rate_hz"
    grep -q "parameter sensor.gnss.rate_hz = 5 accepted: in force after a restart" "$out/plant.txt" ||
      { cat "$out/plant.txt"; fail "no restart notice for the rate"; }
    param save || fail "save"
    [ -s "$pf" ] || fail "no parameter file after save"
    kill -KILL $plant; wait $plant 2>/dev/null
    : >"$out/plant.txt"
    start_plant; wait_plant
    param get esc.ambient_K | grep -q "^esc.ambient_K = 310 " || fail "after kill -9 and a new start: $(param get esc.ambient_K)"
    grep -q "parameters loaded from $pf: 48 parameters, 2 differ" "$out/plant.txt" || { cat "$out/plant.txt"; fail "load message"; }
    grep -q "parameters: sensor.gnss.rate_hz = 5 (default 10)" "$out/plant.txt" || fail "the rate is not in the log"
    # Out of range: refused (exit 1), the answer shows the old value, nothing changes.
    param set esc.ambient_K 500 >"$out/refused.txt" 2>&1 && fail "an out-of-range value was accepted"
    grep -q "refused esc.ambient_K = 500: it keeps 310 (allowed range \[200, 400\]" "$out/refused.txt" ||
      fail "refusal message: $(cat "$out/refused.txt")"
    param get esc.ambient_K | grep -q "^esc.ambient_K = 310 " || fail "the refused set changed the value"
    param set esc.ambient_K 320 >/dev/null || fail "second set"
    param stats >"$out/stats.txt" || fail "stats"
    grep -qE "^can0 frames tx [1-9]" "$out/stats.txt" || fail "stats: $(cat "$out/stats.txt")"
    # RestartNode: the same process re-executes (same pid), the unsaved 320 is gone, the saved 310 back.
    param restart || fail "restart"
    sleep 1; wait_plant
    kill -0 $plant || fail "windhover-plant did not come back as the same process"
    grep -q "restarting (uavcan.protocol.RestartNode)" "$out/plant.txt" || fail "no restart in the log"
    param get esc.ambient_K | grep -q "^esc.ambient_K = 310 " || fail "after restart: $(param get esc.ambient_K)"
    param erase || fail "erase"
    [ ! -e "$pf" ] || fail "the file is still there after erase"
    kill -TERM $plant; wait $plant
    kill -INT $dump; wait $dump 2>/dev/null
    mv "$out"/candump-*.log "$out/candump.log"
    "$b/tools/candump/windhover-candump" "$out/candump.log" >"$out/decoded.txt" || fail "windhover-candump"
    for t in param.GetSet.Request param.GetSet.Response param.ExecuteOpcode.Request param.ExecuteOpcode.Response \
             RestartNode.Request RestartNode.Response GetTransportStats.Request GetTransportStats.Response; do
      k=$(grep -c " $t " "$out/decoded.txt")
      echo "$t: $k transfers decoded"
      [ "$k" -ge 1 ] || fail "no $t decoded"
    done
    # The ESCs' temperature: 298 K (float16 of 298.15) at the first start, 310 K after each
    # start on the saved file (the kill -9 one and the RestartNode one).
    temps=$(grep "src=20 esc.Status " "$out/decoded.txt" | sed -n 's/.* temperature=\([0-9.]*\) .*esc_index=0$/\1/p' | tr '\n' ' ')
    echo "esc.Status temperature of ESC 0, at each start: $temps"
    [ "$temps" = "298.25 310 310 " ] || fail "esc.Status temperatures $temps, expected 298.25 310 310"
    ;;
  pilot)
    # A flight with a pilot (docs/pilot.md), lockstep at 400 Hz: windhover-pilot plays
    # tests/sil/pilot_flight.txt as RCInput from node 30, windhover-fc --pilot rc flies it, the
    # plant stands the vehicle on a ground at its start height (--ground-at-start). Arm by switch,
    # climb, hold, fly forward under the stick, RC lost (the receiver goes silent), land, disarm on
    # touchdown. Each transition must appear in the fc log at its time: the fc's lockstep clock is
    # the pilot's (the plant's state count) plus 1 s; the bounds below say what else each allows.
    b=$build
    (cd "$out" && exec candump -l -r 33554432 vcan0 2>"$out/candump.txt") &
    candump_pid=$!
    sleep 0.3
    "$b/sil/can/windhover-plant" --lockstep --scenario hover --rate-hz 400 --duration-s 60 --ground-at-start \
      --log "$out/plant_log.csv" 2>"$out/plant.txt" &
    plant=$!
    "$b/tools/pilot/windhover-pilot" --lockstep --state-rate-hz 400 --script "$root/tests/sil/pilot_flight.txt" \
      2>"$out/pilot.txt" &
    pilot=$!
    "$b/boards/linux/windhover-fc" --lockstep --pilot rc --rate-hz 400 --duration-s 17 --telemetry-every 0 \
      --log "$out/fc_log.csv" 2>"$out/fc.txt"
    fc_status=$?
    kill -INT $plant 2>/dev/null; wait $plant; plant_status=$?
    wait $pilot; pilot_status=$?
    sleep 0.5; kill -INT $candump_pid 2>/dev/null; wait $candump_pid 2>/dev/null
    mv "$out"/candump-*.log "$out/candump.log" 2>/dev/null
    grep "pilot t=" "$out/fc.txt"
    [ $fc_status -eq 0 ] || { cat "$out/fc.txt"; fail "windhover-fc exited $fc_status"; }
    [ $plant_status -eq 0 ] || { cat "$out/plant.txt"; fail "windhover-plant exited $plant_status"; }
    [ $pilot_status -eq 0 ] || { cat "$out/pilot.txt"; fail "windhover-pilot exited $pilot_status"; }
    $py - "$out/fc.txt" "$out/plant_log.csv" <<'PY' || fail "a transition out of its bounds"
import csv, re, sys
events = [(float(m.group(1)), m.group(2)) for m in
          (re.search(r"pilot t=([0-9.]+) s (.*)$", l) for l in open(sys.argv[1])) if m]
def at(text):
    ts = [t for t, e in events if e == text]
    assert ts, f"no '{text}' in the fc log: {events}"
    return ts[0]
OFF = 1.0025  # fc lockstep clock = pilot time + 1 s + its first period
# The plant drives time and does not wait for the pilot: the pilot reads each state and answers,
# but its RCInput reaches the fc as late as the pilot process runs behind the lockstep flight
# (measured 0.10 s of simulated time in four runs inside user-mode Linux, 0.66 s in another).
# So the rules are judged on the fc's clock against what it received (the RCInput's arrival it
# logs), exactly; against the script only that nothing happens before the pilot asked for it.
PERIOD = 1.0 / 400
def received(prefix):
    for t, e in events:
        m = re.match(re.escape(prefix) + r".*received t=([0-9.]+) s\)$", e)
        if m:
            return t, float(m.group(1))
    raise AssertionError(f"no '{prefix}' in the fc log: {events}")
# Armed on the step that took the switch's RCInput (throttle down, checks passing).
switch_t, switch_rx = received("arm switch on")
armed_fc = at("armed")
# The fc prints its times to 1 ms (PRINTED: a difference of two printed times is up to 1 ms off,
# a printed time against an exact one up to 0.5 ms); it steps every 2.5 ms, so a step early or
# late is still caught.
PRINTED = 0.001
assert switch_rx - PRINTED <= armed_fc <= switch_rx + 2 * PERIOD + PRINTED, f"armed at {armed_fc:.3f} s, the switch arrived at {switch_rx:.3f} s"
armed = armed_fc - OFF
# (2.0025 s prints as 2.002: a pilot that is not behind at all arms exactly at the switch, which
# reads 0.5 ms early.)
assert armed >= 1.0 - PRINTED / 2, f"armed at {armed:.3f} s, before the script's switch (1.0 s)"
assert at("mode position hold") == armed_fc
# RC lost 0.5 s (COM_RC_LOSS_T) after the last RCInput arrived, within a step.
# (the first "rc lost" line may come before the first RCInput: no link yet)
lost_fc, last_rx = next((t, float(re.search(r"received t=([0-9.]+)", e).group(1))) for t, e in events
                        if e.startswith("rc lost (") and t > armed_fc)
assert last_rx + 0.5 - PRINTED <= lost_fc <= last_rx + 0.5 + 2 * PERIOD + PRINTED, f"rc lost at {lost_fc:.3f} s, last RCInput {last_rx:.3f} s"
lost = lost_fc - OFF
assert lost >= 7.5 - 0.02, f"rc lost at {lost:.3f} s, before the script's silence (7.0 s) + 0.5 s"
assert abs(at("mode rc-loss land") - lost_fc) < 1e-6
disarmed = [t - OFF for t, e in events if e == "disarmed"][-1]
assert [e for t, e in events if e == "landed: disarming"], "not disarmed by the land detector"
assert not [e for t, e in events if e.startswith("failsafe")], "failed safe"
# The plant's log: its time starts at arming (the scenario's clock), z up, the ground at z0.
rows = list(csv.DictReader(open(sys.argv[2])))
fly = [(float(r["t_s"]) + armed, float(r["x_m"]), float(r["z_m"]), float(r["vz_m_s"])) for r in rows if float(r["t_s"]) > 0]
z0 = float(rows[0]["z_m"])
def state(t):
    return min(fly, key=lambda s: abs(s[0] - t))
# (Over whole phases, not at script times: the pilot's lag shifts them.)
top = max(s[2] for s in fly if s[0] < lost) - z0
assert top > 1.2, f"climbed only {top:.2f} m before the RC loss"
x_fwd = state(lost)[1] - state(3.9)[1]
assert 1.8 <= x_fwd <= 2.9, f"pitch forward moved {x_fwd:.2f} m (2 s at 1.16 m/s: 2.3 m)"
# Landing: descends at 0.7 m/s (MPC_LAND_SPEED), touchdown, then disarm land_time (2 s) after the
# land detector's condition holds: from the height at RC loss, the descent takes h / 0.7 s.
h = state(lost)[2] - z0
touch = next(s[0] for s in fly if s[0] > lost and s[2] - z0 < 0.02)
assert lost + h / 0.7 - 1.0 <= touch <= lost + h / 0.7 + 2.0, f"touchdown at {touch:.2f} s from {h:.2f} m at {lost:.2f} s"
assert touch + 2.0 <= disarmed <= touch + 4.0, f"disarmed at {disarmed:.3f} s, touchdown at {touch:.3f} s"
print(f"armed {armed:.3f} s, rc lost {lost:.3f} s at {h:.2f} m, touchdown {touch:.2f} s, disarmed {disarmed:.3f} s, "
      f"forward {x_fwd:.2f} m")
PY
    "$build/tools/candump/windhover-candump" "$out/candump.log" >"$out/decoded.txt" || fail "windhover-candump"
    n=$(grep -c "src=30 rc.RCInput" "$out/decoded.txt")
    echo "rc.RCInput from node 30: $n transfers decoded"
    # Every RCInput the pilot sent decodes. How many it sends is the pilot's: it paces itself by
    # the plant states it sees and is not part of the lockstep, so it lags by an unbounded amount
    # (once 283 for 7 s of script at 50 Hz); the transitions above judge the flight.
    sent=$(sed -n 's/^windhover-pilot: \([0-9]*\) RCInput sent.*/\1/p' "$out/pilot.txt")
    [ -n "$sent" ] || fail "windhover-pilot did not say how many RCInput it sent: $(tail -3 "$out/pilot.txt")"
    [ "$n" -eq "$sent" ] || fail "$n RCInput transfers decoded, windhover-pilot sent $sent"
    ;;
  dna)
    # Dynamic node ID allocation (docs/dna.md), lockstep. 1: windhover-fc --dna-table on a fresh
    # table, windhover-plant --node-id auto gets 20 (its preferred id) over vcan0 and the flight
    # runs. 2: windhover-fc restarted on the same table (--no-arm, it only serves) gives a
    # restarted plant 20 again, and again after one more plant restart; a plant with another
    # unique_id preferring 20 gets 21. Every Allocation frame decodes with windhover-candump, and
    # the plant sends nothing but anonymous requests until it has its id.
    b=$build
    tbl="$out/dna.bin"
    (cd "$out" && exec candump -l -r 33554432 vcan0 2>"$out/candump.txt") &
    candump_pid=$!
    sleep 0.3
    "$b/boards/linux/windhover-fc" --lockstep --rate-hz 400 --duration-s 3 --telemetry-every 0 --dna-table "$tbl" \
      2>"$out/fc1.txt" &
    fc=$!
    sleep 0.3
    "$b/sil/can/windhover-plant" --lockstep --scenario hover --rate-hz 400 --duration-s 60 --node-id auto \
      2>"$out/plant1.txt" &
    plant=$!
    wait $fc; fc_status=$?
    kill -INT $plant 2>/dev/null; wait $plant; plant_status=$?
    [ $fc_status -eq 0 ] || { cat "$out/fc1.txt"; fail "windhover-fc exited $fc_status"; }
    [ $plant_status -eq 0 ] || { cat "$out/plant1.txt"; fail "windhover-plant exited $plant_status"; }
    grep "allocated\|dna:" "$out/plant1.txt" "$out/fc1.txt"
    grep -q "windhover-plant: node id 20 allocated by node 10 " "$out/plant1.txt" || fail "the plant did not get node 20"
    grep -q "windhover-plant: node 20 on vcan0" "$out/plant1.txt" || fail "the plant did not start as node 20"
    grep -q "dna: node id 20 allocated to unique_id " "$out/fc1.txt" || fail "the allocator did not log the allocation"
    grep -q "dna: table saved to $tbl (1 entry)" "$out/fc1.txt" || fail "the table was not saved"
    [ "$(stat -c %s "$tbl")" -eq 33 ] || fail "the table file is $(stat -c %s "$tbl") bytes, not 33 (one entry)"
    # The flight ran: armed, fed by the plant's states, no failsafe.
    grep -q " 0 failsafes" "$out/fc1.txt" || { cat "$out/fc1.txt"; fail "the controller failed safe"; }
    states=$(sed -n 's/.*node: \([0-9]*\) states.*/\1/p' "$out/fc1.txt")
    echo "flight after the allocation: $states states"
    [ -n "$states" ] && [ "$states" -ge 1150 ] || fail "only ${states:-?} states for 3 s at 400 Hz"
    grep -q "steps (.*); RawCommand [1-9]" "$out/plant1.txt" || fail "the plant took no RawCommand: $(tail -1 "$out/plant1.txt")"

    "$b/boards/linux/windhover-fc" --lockstep --no-arm --rate-hz 400 --telemetry-every 0 --dna-table "$tbl" \
      2>"$out/fc2.txt" &
    fc=$!
    sleep 0.3
    # Starts a plant with --node-id auto and the extra options, waits for its allocation, stops it.
    allocate() {  # allocate LOG [options]
      local log=$1; shift
      "$b/sil/can/windhover-plant" --lockstep --scenario hover --rate-hz 400 --duration-s 60 --arm-timeout-s 30 "$@" \
        2>"$log" &
      local p=$!
      for _ in $(seq 1 100); do grep -q "allocated by node" "$log" && break; sleep 0.1; done
      kill -INT $p 2>/dev/null; wait $p
      grep -o "node id [0-9]* allocated by node [0-9]*" "$log" || { cat "$log"; fail "no allocation in 10 s"; }
    }
    allocate "$out/plant2.txt" --node-id auto | grep -q "node id 20 allocated by node 10" || fail "restarted plant: not 20"
    allocate "$out/plant3.txt" --node-id auto:20 | grep -q "node id 20 allocated by node 10" || fail "plant again: not 20"
    allocate "$out/plant4.txt" --node-id auto:20 --unique-id 00112233445566778899aabbccddeeff |
      grep -q "node id 21 allocated by node 10" || fail "another unique_id preferring 20 did not get 21"
    kill -TERM $fc; wait $fc
    grep "dna:" "$out/fc2.txt"
    grep -q "dna: table loaded from $tbl: 1 entry$" "$out/fc2.txt" || fail "the restarted fc did not load the table"
    [ "$(grep -c "dna: node id 20 given again to the known unique_id" "$out/fc2.txt")" -eq 2 ] ||
      fail "the restarted fc did not give 20 again twice"
    grep -q "dna: node id 21 allocated to unique_id 00112233445566778899aabbccddeeff" "$out/fc2.txt" || fail "no 21"
    [ "$(stat -c %s "$tbl")" -eq 50 ] || fail "the table file is $(stat -c %s "$tbl") bytes, not 50 (two entries)"

    sleep 0.3; kill -INT $candump_pid 2>/dev/null; wait $candump_pid 2>/dev/null
    mv "$out"/candump-*.log "$out/candump.log"
    "$b/tools/candump/windhover-candump" "$out/candump.log" >"$out/decoded.txt" || fail "windhover-candump"
    req=$(grep -c "src=anon dynamic_node_id.Allocation " "$out/decoded.txt")
    rep=$(grep -c "src=10 dynamic_node_id.Allocation " "$out/decoded.txt")
    echo "dynamic_node_id.Allocation decoded: $req anonymous requests, $rep replies from node 10"
    [ "$req" -ge 12 ] && [ "$rep" -ge 12 ] || fail "four allocations take 3 requests and 3 replies each"
    grep -q "src=10 dynamic_node_id.Allocation tid=[0-9]* node_id=20 first_part_of_unique_id=false unique_id=[0-9A-F]\{32\}$" \
      "$out/decoded.txt" || fail "no decoded reply granting node 20 with the whole unique_id"
    grep -q "src=10 dynamic_node_id.Allocation tid=[0-9]* node_id=21 .* unique_id=00112233445566778899AABBCCDDEEFF$" \
      "$out/decoded.txt" || fail "no decoded reply granting node 21"
    # Until the first grant of node 20, nothing from node 20: the plant sends only anonymous requests.
    $py - "$out/candump.log" <<'PY' || fail "the plant sent more than anonymous requests before it had an id"
import sys
frames = [l.split()[2].split("#") for l in open(sys.argv[1]) if "#" in l]
ids = [(int(i, 16), d) for i, d in frames]
src = lambda i: i & 0x7F
msg = lambda i: not (i >> 7) & 1
anon = [k for k, (i, d) in enumerate(ids) if msg(i) and src(i) == 0]
first20 = next(k for k, (i, d) in enumerate(ids) if msg(i) and src(i) == 20)
assert anon and anon[0] < first20, "no anonymous request before the plant's first frame as node 20"
# The grant: the first frame of node 10's 3-frame reply (CRC in bytes 0-1, then node_id << 1).
grant = next(k for k, (i, d) in enumerate(ids) if msg(i) and src(i) == 10 and (i >> 8) & 0xFFFF == 1
             and len(d) == 16 and int(d[14:16], 16) & 0xC0 == 0x80 and int(d[4:6], 16) >> 1 == 20)
assert grant < first20, f"node 20's first frame (#{first20}) before the grant (#{grant})"
print(f"{len(anon)} anonymous frames; the first frame from node 20 (#{first20}) follows the grant (#{grant})")
PY
    ;;
  *) echo "unknown case '$case'"; exit 2 ;;
esac
if [ -n "${WINDHOVER_SIL_KEEP:-}" ]; then
  cp "$out/fc_log.csv" "$out/fc_log.ulg" "$out/plant_log.csv" "$out/plant_log.ulg" "$WINDHOVER_SIL_KEEP/" ||
    fail "cannot keep the controller's and the plant's logs for the host's checks"
fi
echo "PASS: $case"
rm -rf "$out"
