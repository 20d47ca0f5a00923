#!/usr/bin/env python3
"""Times a reaction on the bus from a `candump -L` log of the controller's side (vcan0).

  bus_latency.py failsafe BUS_LOG MIN_MS MAX_MS

failsafe: from the last complete windhover.sil.VehicleState of the plant (node 20) before the
controller (node 10) switches its safety.ArmingStatus from armed (255) to disarmed (0), to that
switch. The controller sends ArmingStatus at once when its armed state changes
(firmware/app/fc_node.hpp), so this is its failsafe latency as the bus sees it. Prints the figure;
exits 1 if there is no such switch or it did not come between MIN_MS (not before the stale limit)
and MAX_MS.
"""
import sys

STATE_ID = (8 << 24) | (20917 << 8) | 20   # prio 8, VehicleState, node 20
ARMING_ID = (16 << 24) | (1100 << 8) | 10  # prio 16, ArmingStatus, node 10


def frames(path):
    for line in open(path):
        parts = line.split()
        if len(parts) != 3 or "#" not in parts[2]:
            continue
        can_id, data = parts[2].split("#", 1)
        yield float(parts[0].strip("()")), int(can_id, 16), bytes.fromhex(data)


def main():
    mode, path, min_ms, limit_ms = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    if mode != "failsafe":
        raise SystemExit(__doc__)
    last_state = None
    armed = False
    for t, can_id, data in frames(path):
        if can_id == STATE_ID and data and data[-1] & 0x40:  # end of a state transfer
            last_state = t
        elif can_id == ARMING_ID and len(data) == 2:
            if data[0] == 255:
                armed = True
            elif data[0] == 0 and armed:
                if last_state is None:
                    raise SystemExit("bus_latency.py: disarmed before any state")
                latency_ms = (t - last_state) * 1e3
                print(f"failsafe latency on the bus: last state at {last_state:.6f}, ArmingStatus 0 at {t:.6f}: "
                      f"{latency_ms:.1f} ms (expected {min_ms:g} to {limit_ms:g} ms)")
                sys.exit(0 if min_ms <= latency_ms <= limit_ms else 1)
    raise SystemExit("bus_latency.py: the controller never switched from armed to disarmed on the bus")


if __name__ == "__main__":
    main()
