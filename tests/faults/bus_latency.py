#!/usr/bin/env python3
"""Times a reaction on the bus from a `candump -L` log of the controller's side (vcan0).

  bus_latency.py failsafe BUS_LOG MIN_MS MAX_MS [--sequence N [--state-period-ms P]]

failsafe: from the last windhover.sil.VehicleState of the plant (node 20) that the controller
(node 10) flew on to the moment the controller switches its safety.ArmingStatus from armed (255)
to disarmed (0). The controller sends ArmingStatus at once when its armed state changes
(firmware/app/fc_node.hpp), so this is its failsafe latency as the bus sees it. Prints the figure;
exits 1 if there is no such switch or it did not come between MIN_MS (not before the stale limit)
and MAX_MS.

Which state is the last one flown: with --sequence N (the last row of the controller's log), the
transfer whose first frame carries the state sequence number N; the controller stamps a state with
the reception of its first frame (firmware/app/fc_node.hpp), so that frame's time is where its
stale limit starts. Without it, the last state transfer complete in the log. The log alone can
mislead: inside an emulated kernel candump now and then loses frames that the controller got
(measured in user-mode Linux: the last 84 ms of states before a silence, whole to the controller,
had only their first 2 or 3 of 7 frames in candump's log, so the last complete one was 84 ms too
early; and after a kill of the plant the first frames of the last two states were missing). When
state N's first frame is lost too, the time is taken from the last frame of any state in the log:
that may be a transfer cut by the silence, up to one state period (P, default 2.5 ms) after
state N, so MIN_MS is lowered by P; a loss before it can only make the latency look longer.
"""
import argparse
import struct
import sys

STATE_ID = (8 << 24) | (20917 << 8) | 20   # prio 8, VehicleState, node 20
ARMING_ID = (16 << 24) | (1100 << 8) | 10  # prio 16, ArmingStatus, node 10
START_OF_TRANSFER, END_OF_TRANSFER = 0x80, 0x40


def frames(path):
    for line in open(path):
        parts = line.split()
        if len(parts) != 3 or "#" not in parts[2]:
            continue
        can_id, data = parts[2].split("#", 1)
        yield float(parts[0].strip("()")), int(can_id, 16), bytes.fromhex(data)


def state_sequence(first_frame):
    """The sequence number (uint32, the state's first field) of a multi-frame state's first frame,
    after its 2-byte transfer CRC; None if the frame is too short to hold it."""
    payload = first_frame[:-1]
    return struct.unpack_from("<I", payload, 2)[0] if len(payload) >= 6 else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mode", choices=["failsafe"])
    ap.add_argument("bus_log")
    ap.add_argument("min_ms", type=float)
    ap.add_argument("max_ms", type=float)
    ap.add_argument("--sequence", type=int, help="the state sequence number of the controller's last flown step")
    ap.add_argument("--state-period-ms", type=float, default=2.5, help="the plant's state period (default 2.5)")
    a = ap.parse_args()
    last_state = None  # (time, what): the reference
    last_frame = None  # the time of the last frame of any state
    armed = False
    for t, can_id, data in frames(a.bus_log):
        if can_id == STATE_ID and data:
            tail = data[-1]
            last_frame = t
            if a.sequence is None:
                if tail & END_OF_TRANSFER:
                    last_state = (t, "the last complete state")
            elif tail & START_OF_TRANSFER and state_sequence(data) == a.sequence:
                last_state = (t, f"the first frame of state {a.sequence}")
        elif can_id == ARMING_ID and len(data) == 2:
            if data[0] == 255:
                armed = True
            elif data[0] == 0 and armed:
                min_ms = a.min_ms
                if last_state is None and a.sequence is not None and last_frame is not None:
                    last_state = (last_frame, f"the last state frame in the log (candump lost state {a.sequence}'s first frame)")
                    min_ms -= a.state_period_ms
                if last_state is None:
                    raise SystemExit("bus_latency.py: disarmed before any state is in the log")
                latency_ms = (t - last_state[0]) * 1e3
                print(f"failsafe latency on the bus: {last_state[1]} at {last_state[0]:.6f}, ArmingStatus 0 at {t:.6f}: "
                      f"{latency_ms:.1f} ms (expected {min_ms:g} to {a.max_ms:g} ms)")
                sys.exit(0 if min_ms <= latency_ms <= a.max_ms else 1)
    raise SystemExit("bus_latency.py: the controller never switched from armed to disarmed on the bus")


if __name__ == "__main__":
    main()
