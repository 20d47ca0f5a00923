#!/usr/bin/env python3
"""A third node on the bus that sends well-formed DroneCAN transfers it should not: commands and
telemetry from a node id the receivers do not trust (or, to show that the receivers would obey
them, from the trusted one). Real SocketCAN frames, each transfer split as DroneCAN does (tail
byte, transfer id, toggle; multi-frame transfers with the CRC seeded by the type's signature).

  spoof.py IFACE SOURCE_NODE KIND RATE_HZ DURATION_S [--count-file FILE] [--wait-for FILE]

KIND: rawcommand (esc.RawCommand, 4 ESCs at full forward throttle 8191)
      armed      (safety.ArmingStatus = 255, fully armed)
      state      (windhover.sil.VehicleState: valid, 2 m off in x and tilted 0.3 rad, 7 frames)
      escstatus  (esc.Status of ESC 0..3 in turn, 9000 rpm, 3 frames)
Prints how many transfers it sent; with --count-file also writes that number there (once done).
--wait-for: create FILE.ready once the socket is bound, then start sending only once FILE exists
(so that the interpreter's start-up, slow inside user-mode Linux, happens before the flight).
"""
import os
import socket
import struct
import sys
import time

SIGNATURES = {  # docs/dronecan.md; VehicleState: windhover-dsdl-signature
    1030: 0x217F5C87D7EC951D,
    1100: 0x8700F375556A8003,
    20917: 0xEA1BC4ED7EFAB876,
    1034: 0xA9AF28AEA2FBB254,
}
PRIORITY = {1030: 7, 1100: 16, 20917: 8, 1034: 16}


def crc16(data, crc=0xFFFF):
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def seed(signature):
    return crc16(struct.pack("<Q", signature))


class BitWriter:
    """DSDL bit packing (docs/dronecan.md "Bit order"): little-endian pieces, each MSB-first."""

    def __init__(self):
        self.bits = []

    def uint(self, value, n):
        value &= (1 << n) - 1
        while n > 0:
            count = min(8, n)
            piece = value & 0xFF
            self.bits += [(piece >> (count - 1 - i)) & 1 for i in range(count)]
            value >>= 8
            n -= count

    def bytes(self):
        bits = self.bits + [0] * (-len(self.bits) % 8)
        return bytes(int("".join(map(str, bits[i:i + 8])), 2) for i in range(0, len(bits), 8))


def f16(x):
    return struct.unpack("<H", struct.pack("<e", x))[0]


def payload(kind, k):
    w = BitWriter()
    if kind == "rawcommand":
        for _ in range(4):
            w.uint(8191, 14)
        return 1030, w.bytes()
    if kind == "armed":
        w.uint(255, 8)
        return 1100, w.bytes()
    if kind == "state":
        w.uint(k, 32)
        for v in (2.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.3, 0.3, 0.0):
            w.uint(struct.unpack("<I", struct.pack("<f", v))[0], 32)
        for v in (0.0, 0.0, 0.0):
            w.uint(f16(v), 16)
        w.uint(1, 8)
        return 20917, w.bytes()
    if kind == "escstatus":
        w.uint(0, 32)
        for v in (16.8, 3.0, 300.0):
            w.uint(f16(v), 16)
        w.uint(9000, 18)
        w.uint(50, 7)
        w.uint(k % 4, 5)
        return 1034, w.bytes()
    raise SystemExit(f"spoof.py: unknown kind '{kind}' (rawcommand, armed, state, escstatus)")


def frames(dtid, data, source, tid):
    can_id = (PRIORITY[dtid] << 24) | (dtid << 8) | source | socket.CAN_EFF_FLAG
    if len(data) <= 7:
        return [(can_id, data + bytes([0xC0 | tid]))]
    body = struct.pack("<H", crc16(data, seed(SIGNATURES[dtid]))) + data
    out = []
    for i in range(0, len(body), 7):
        chunk = body[i:i + 7]
        tail = (0x80 if i == 0 else 0) | (0x40 if i + 7 >= len(body) else 0) | (0x20 if (i // 7) % 2 else 0) | tid
        out.append((can_id, chunk + bytes([tail])))
    return out


def main():
    args = sys.argv[1:]
    count_file = wait_for = None
    if "--count-file" in args:
        i = args.index("--count-file")
        count_file = args[i + 1]
        del args[i:i + 2]
    if "--wait-for" in args:
        i = args.index("--wait-for")
        wait_for = args[i + 1]
        del args[i:i + 2]
    if len(args) != 5:
        raise SystemExit(__doc__)
    iface, source, kind, rate, duration = args[0], int(args[1]), args[2], float(args[3]), float(args[4])
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind((iface,))
    if wait_for:
        open(wait_for + ".ready", "w").close()  # bound and waiting
    while wait_for and not os.path.exists(wait_for):
        time.sleep(0.01)
    period = 1.0 / rate
    start = time.monotonic()
    sent = 0
    while time.monotonic() - start < duration:
        dtid, data = payload(kind, sent)
        for can_id, frame_data in frames(dtid, data, source, sent % 32):
            s.send(struct.pack("=IB3x8s", can_id, len(frame_data), frame_data.ljust(8, b"\0")))
        sent += 1
        next_time = start + sent * period
        delay = next_time - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    print(f"spoof.py: sent {sent} {kind} transfers from node {source} on {iface}")
    if count_file:
        with open(count_file, "w") as f:
            f.write(f"{sent}\n")


if __name__ == "__main__":
    main()
