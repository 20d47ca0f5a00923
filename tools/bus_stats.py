#!/usr/bin/env python3
"""Figures of a SIL flight's CAN traffic from its candump log (candump -l / -L format).

  tools/bus_stats.py candump.log [--bitrate 1000000] [--fc-node 10] [--plant-node 20]
                     [--sim-seconds S]

Prints, per message type, frames per second over the flight; the total frame rate; the bus load
a classic CAN bus of the given bit rate would carry (frame bits counted as canbusload counts them
without bit stuffing, and with the worst-case stuffing bound); the RawCommand rate; and the
latency from each state estimate (the last frame of a windhover.sil.VehicleState transfer) to the
next RawCommand on the bus: the state -> command round trip of the flight controller.
canbusload itself measures live interfaces: replay the log with canplayer while it runs (docs/sil.md).
--sim-seconds S: rates per second of simulated flight (a lockstep log runs slower or faster than
real time; S is the flight's simulated length). It also prints the load of the traffic that would
cross a real board's bus: everything but the SIL's ground truth (windhover.sil.VehicleState) and
the IMU (RawIMU: on a flight board the IMU sits on SPI, boards/stm32h743/drivers/icm42688.hpp).
Standard library only.
"""
import argparse
import statistics
import sys

NAMES = {341: "NodeStatus", 1030: "esc.RawCommand", 1034: "esc.Status", 1100: "ArmingStatus",
         20917: "windhover.sil.VehicleState", 1: "GetNodeInfo", 1003: "ahrs.RawIMU",
         1028: "air_data.StaticPressure", 1029: "air_data.StaticTemperature",
         1002: "ahrs.MagneticFieldStrength2", 1063: "gnss.Fix2", 20918: "windhover.sil.ExternalPose"}
NOT_ON_A_REAL_BUS = {20917, 1003}


def frame_bits(dlc, stuffed):
    # Extended data frame: SOF 1, id 29 + SRR/IDE/RTR 3, r1 r0 2, DLC 4, data 8*dlc, CRC 15,
    # CRC delimiter 1, ACK 2, EOF 7, intermission 3 = 67 + 8*dlc bits. Stuff bits can occur in
    # the 54 + 8*dlc bits from SOF to the CRC, at most one per 4 after the first.
    bits = 67 + 8 * dlc
    if stuffed:
        bits += (54 + 8 * dlc - 1) // 4
    return bits


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("--bitrate", type=int, default=1_000_000)
    ap.add_argument("--fc-node", type=int, default=10)
    ap.add_argument("--plant-node", type=int, default=20)
    ap.add_argument("--sim-seconds", type=float, default=0.0)
    a = ap.parse_args()
    try:
        lines = open(a.log).read().splitlines()
    except OSError as e:
        print(f"bus_stats.py: cannot read {a.log}: {e.strerror}", file=sys.stderr)
        return 2
    frames = []
    for n, line in enumerate(lines, 1):
        parts = line.split()
        if len(parts) < 3 or "#" not in parts[2]:
            print(f"bus_stats.py: {a.log}:{n}: not a candump -l line, skipped", file=sys.stderr)
            continue
        t = float(parts[0].strip("()"))
        ident, data = parts[2].split("#", 1)
        frames.append((t, int(ident, 16), len(data) // 2, bytes.fromhex(data) if data else b""))
    if len(frames) < 2:
        print(f"bus_stats.py: {a.log} has fewer than two frames", file=sys.stderr)
        return 2
    span = frames[-1][0] - frames[0][0]
    if a.sim_seconds < 0:
        print("bus_stats.py: --sim-seconds must be positive", file=sys.stderr)
        return 2
    if a.sim_seconds > 0:
        span = a.sim_seconds
    per_type, bits_plain, bits_stuffed = {}, 0, 0
    real_plain, real_stuffed = 0, 0
    raw_times, state_end_times = [], []
    for t, ident, dlc, data in frames:
        service = (ident >> 7) & 1
        dtid = (ident >> 16) & 0xFF if service else (ident >> 8) & 0xFFFF
        src = ident & 0x7F
        name = NAMES.get(dtid, f"dtid {dtid}") + (" (service)" if service else "")
        per_type[name] = per_type.get(name, 0) + 1
        bits_plain += frame_bits(dlc, False)
        bits_stuffed += frame_bits(dlc, True)
        if service or dtid not in NOT_ON_A_REAL_BUS:
            real_plain += frame_bits(dlc, False)
            real_stuffed += frame_bits(dlc, True)
        tail = data[-1] if data else 0
        if not service and dtid == 1030 and src == a.fc_node and tail & 0x80:
            raw_times.append(t)
        if not service and dtid == 20917 and src == a.plant_node and tail & 0x40:
            state_end_times.append(t)
    per = "simulated s" if a.sim_seconds > 0 else "s"
    print(f"{len(frames)} frames over {span:.2f} {per}: {len(frames) / span:.0f} frames/s")
    for name, count in sorted(per_type.items(), key=lambda kv: -kv[1]):
        print(f"  {name:32s} {count / span:8.1f} frames/s")
    load_plain = bits_plain / span / a.bitrate * 100
    load_stuffed = bits_stuffed / span / a.bitrate * 100
    print(f"bus load at {a.bitrate / 1e6:g} Mbit/s: {load_plain:.1f}% without stuff bits, "
          f"{load_stuffed:.1f}% with the worst-case stuffing bound")
    if per_type:
        print(f"a real board's bus (no VehicleState, IMU on SPI) at {a.bitrate / 1e6:g} Mbit/s: "
              f"{real_plain / span / a.bitrate * 100:.1f}% without stuff bits, "
              f"{real_stuffed / span / a.bitrate * 100:.1f}% with the worst-case stuffing bound")
    if len(raw_times) > 1:
        print(f"RawCommand from node {a.fc_node}: {(len(raw_times) - 1) / (raw_times[-1] - raw_times[0]):.1f} Hz")
    latencies, j = [], 0
    for t in raw_times:
        while j + 1 < len(state_end_times) and state_end_times[j + 1] <= t:
            j += 1
        if state_end_times and state_end_times[j] <= t:
            latencies.append((t - state_end_times[j]) * 1e3)
    if latencies:
        latencies.sort()
        p99 = latencies[min(len(latencies) - 1, int(0.99 * (len(latencies) - 1)))]
        print(f"state -> RawCommand on the bus: median {statistics.median(latencies):.3f} ms, p99 {p99:.3f} ms, "
              f"max {latencies[-1]:.3f} ms ({len(latencies)} commands)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
