#!/usr/bin/env python3
"""Writes example.candump: a short `candump -L` log of a DroneCAN bus for windhover-candump.

This is an independent implementation of the wire rules of docs/dronecan.md
(python3 standard library only: binascii.crc_hqx is CRC-16-CCITT with a chosen initial value),
so the C++ decoder is checked against frames it did not produce itself.
Run: python3 make_example_candump.py > example.candump
"""
import binascii
import struct

SIGNATURES = {  # docs/dronecan.md
    "NodeStatus": 0x0F0868D0C1A7C6F1,
    "GetNodeInfo": 0xEE468A8121C46A9E,
    "RawCommand": 0x217F5C87D7EC951D,
    "Status": 0xA9AF28AEA2FBB254,
    "ArmingStatus": 0x8700F375556A8003,
    "Solution": 0x72A63A3C6F41FA9B,
}


def pack(fields):
    """(value, bits) fields -> bytes: little-endian 8-bit pieces, each MSB-first, zero padded."""
    bits = []
    for value, width in fields:
        value &= (1 << width) - 1
        remaining = width
        while remaining > 0:
            count = min(8, remaining)
            piece = value & 0xFF
            value >>= 8
            remaining -= count
            bits.extend((piece >> i) & 1 for i in range(count - 1, -1, -1))
    bits.extend([0] * (-len(bits) % 8))
    return bytes(int("".join(map(str, bits[i:i + 8])), 2) for i in range(0, len(bits), 8))


def half(x):
    return struct.unpack("<H", struct.pack("<e", x))[0]


def message_id(prio, dtid, src):
    return prio << 24 | dtid << 8 | src


def service_id(prio, dtid, request, dst, src):
    return prio << 24 | dtid << 16 | int(request) << 15 | dst << 8 | 1 << 7 | src


def frames(can_id, payload, signature, tid):
    """Transfer -> list of (can_id, data bytes) per docs/dronecan.md tail byte / CRC rules."""
    if len(payload) <= 7:
        return [(can_id, payload + bytes([0xC0 | tid]))]
    crc = binascii.crc_hqx(struct.pack("<Q", signature) + payload, 0xFFFF)
    stream = struct.pack("<H", crc) + payload
    chunks = [stream[i:i + 7] for i in range(0, len(stream), 7)]
    out = []
    for index, chunk in enumerate(chunks):
        tail = (0x80 if index == 0 else 0) | (0x40 if index == len(chunks) - 1 else 0)
        tail |= (0x20 if index % 2 else 0) | tid
        out.append((can_id, chunk + bytes([tail])))
    return out


def node_status(uptime, health, mode):
    return pack([(uptime, 32), (health, 2), (mode, 3), (0, 3), (0, 16)])


def raw_command(cmds):
    return pack([(c, 14) for c in cmds])


def esc_status(error_count, volts, amps, kelvin, rpm, power, index):
    return pack([(error_count, 32), (half(volts), 16), (half(amps), 16), (half(kelvin), 16),
                 (rpm, 18), (power, 7), (index, 5)])


def node_info(uptime, name):
    status = node_status(uptime, 0, 0)
    software = pack([(0, 8), (1, 8), (1, 8), (0xDEADBEEF, 32), (0, 64)])
    hardware = pack([(1, 8), (0, 8)] + [(0xA0 + i, 8) for i in range(16)] + [(0, 8)])
    return status + software + hardware + name.encode()


def main():
    lines = []
    t = [1700000000_000000]

    def emit(can_id, data, extended=True, step_us=137):
        t[0] += step_us
        ident = "%08X" % can_id if extended else "%03X" % can_id
        lines.append("(%d.%06d) vcan0 %s#%s" % (t[0] // 1000000, t[0] % 1000000, ident,
                                                 data.hex().upper()))

    def emit_transfer(can_id, payload, signature, tid):
        for ident, data in frames(can_id, payload, signature, tid):
            emit(ident, data)

    # Node 101 (an ESC node) and node 10 (the flight controller) come up.
    emit_transfer(message_id(16, 341, 101), node_status(12, 0, 0), SIGNATURES["NodeStatus"], 0)
    emit_transfer(message_id(16, 341, 10), node_status(3, 0, 1), SIGNATURES["NodeStatus"], 0)
    # The flight controller asks node 101 for its info: 0-byte request, 9-frame response.
    emit_transfer(service_id(30, 1, True, 101, 10), b"", SIGNATURES["GetNodeInfo"], 0)
    emit_transfer(service_id(30, 1, False, 10, 101), node_info(12, "org.windhover.esc4"),
                  SIGNATURES["GetNodeInfo"], 0)
    # Arming, then RawCommand (docs/dronecan.md example first), 7 = ArduPilot's RawCommand priority.
    emit_transfer(message_id(16, 1100, 10), bytes([255]), SIGNATURES["ArmingStatus"], 0)
    emit_transfer(message_id(7, 1030, 10), raw_command([8191, -8192, 4096, -1]),
                  SIGNATURES["RawCommand"], 5)
    emit_transfer(message_id(7, 1030, 10), raw_command([1000, 1000, 1000, 1000, 1000]),
                  SIGNATURES["RawCommand"], 6)  # 5 ESCs: 9 bytes, 2 frames
    # Two ESC nodes report status at the same time: their frames interleave.
    a = frames(message_id(16, 1034, 101), esc_status(0, 16.8, 1.0, 313.15, 4500, 40, 0),
               SIGNATURES["Status"], 1)
    b = frames(message_id(16, 1034, 102), esc_status(2, 16.7, 1.5, 310.0, -120, 3, 1),
               SIGNATURES["Status"], 1)
    for (ida, da), (idb, db) in zip(a, b):
        emit(ida, da)
        emit(idb, db)
    # Damaged traffic the decoder must report, each followed by good traffic.
    bad = frames(message_id(16, 1034, 101), esc_status(0, 16.8, 1.0, 313.15, 4501, 40, 0),
                 SIGNATURES["Status"], 2)
    corrupted = bytearray(bad[1][1])
    corrupted[2] ^= 0x01
    emit(bad[0][0], bad[0][1])
    emit(bad[1][0], bytes(corrupted))
    emit(bad[2][0], bad[2][1])                                            # -> bad_crc
    toggled = frames(message_id(7, 1030, 10), raw_command([0, 0, 0, 0]), 0, 7)[0]
    emit(toggled[0], toggled[1][:-1] + bytes([toggled[1][-1] | 0x20]))    # -> bad_toggle
    emit(message_id(20, 20000, 99), bytes([0x01, 0x02, 0x03, 0xC0]))     # -> unaccepted_type
    emit(0x123, bytes([0x11, 0xC0]), extended=False)                    # -> malformed_frame
    emit_transfer(message_id(7, 1030, 10), raw_command([0, 0, 0, 0]), SIGNATURES["RawCommand"], 8)
    lines.append("this line is not a candump line")                      # -> malformed input
    t[0] += 137
    lines.append("(%d.%06d) vcan0 07040A0A#R" % (t[0] // 1000000, t[0] % 1000000))  # ignored
    emit_transfer(message_id(16, 341, 101), node_status(13, 1, 0), SIGNATURES["NodeStatus"], 1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
