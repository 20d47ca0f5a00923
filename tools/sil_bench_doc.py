#!/usr/bin/env python3
"""docs/sil.md's performance and bus-budget tables from one `tools/sil-bench` report.

  tools/sil_bench_doc.py REPORT [--duration-s S] [--agreement BUS_SUMMARY SIM_SUMMARY] [--print]

REPORT is everything one run of tools/sil-bench printed (`tools/sil-bench --doc` keeps it and
calls this). The tables are written between `<!-- sil-bench begin -->` and `<!-- sil-bench end -->`
in whichever document holds them (tools/doc_blocks.py); --print writes them to stdout instead.
A report that lacks a figure the tables need is refused, naming the missing line, so that a
half-finished run never replaces a whole table. --agreement also writes the table of lockstep
against windhover-sim (`<!-- sil-agreement begin/end -->`) from the summary.json of a lockstep
hover (tools/sil-flight) and of windhover-sim flying the same scenario. Standard library only.
"""
import argparse
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_blocks  # noqa: E402

BEGIN, END = "<!-- sil-bench begin -->", "<!-- sil-bench end -->"
AGREE_BEGIN, AGREE_END = "<!-- sil-agreement begin -->", "<!-- sil-agreement end -->"
AXES = (("x", "x_m", "m", "{:.5f}"), ("y", "y_m", "m", "{:.5f}"), ("z", "z_m", "m", "{:.5f}"),
        ("roll", "roll_rad", "rad", "{:.2e}"), ("pitch", "pitch_rad", "rad", "{:.2e}"), ("yaw", "yaw_rad", "rad", "{:.2e}"))


class MissingFigure(Exception):
    pass


def find(pattern, text, what):
    m = re.search(pattern, text, re.M)
    if not m:
        raise MissingFigure(f"the report has no {what} (a line matching /{pattern}/)")
    return m


def lockstep_rows(text):
    rows = []
    for rate in (400, 1000):
        for fmt, name in (("classic", "classic CAN"), ("fd", "CAN FD")):
            m = find(rf"^lockstep +{rate} Hz {fmt} *: (\d+) steps in ([0-9.]+) s: (\d+) steps/s "
                     rf"\(real-time factor ([0-9.]+)x\), ([0-9.]+) frames per step$",
                     text, f"lockstep {rate} Hz {fmt} line")
            steps, wall, per_s, factor, frames = m.groups()
            rows.append(f"| lockstep hover at {rate:g} Hz, {name}, both nodes and candump | {int(steps):,} steps in "
                        f"{wall} s: {per_s} steps/s, real-time factor {factor}; {frames} frames per step |")
    return rows


def tables(text, duration_s):
    where = find(r"^== where: (.+)$", text, "'== where:' line").group(1)
    rtt = find(r"^round trip \[us\]: min ([0-9.]+) +median ([0-9.]+) +p99 ([0-9.]+) +max ([0-9.]+)$", text,
               "canping round-trip line")
    rate = find(r"^rate: (\d+) round trips/s", text, "canping rate line").group(1)
    ms = [float(v) / 1000.0 for v in rtt.groups()]
    lock = find(r"^lockstep: (\d+) steps in ([0-9.]+) s of wall time \(both nodes and candump\): real-time factor "
                r"([0-9.]+)x, ([0-9.]+) ms per step$", text, "1 kHz lockstep line")
    latency = find(r"^state -> RawCommand on the bus: (median .+)$", text, "state -> RawCommand line").group(1)
    rms = find(r"position RMS[^0-9]*([0-9.]+) m", text, "real-time flight's position RMS").group(1)
    out = [f"Measured by `tools/sil-bench --doc` in one run ({where}; {duration_s:g} s flights):", "",
           "| figure | measured |", "|---|---|",
           f"| bare round trip of one frame between two processes (`windhover-canping`, 2000 round trips) | median "
           f"{ms[1]:.3f} ms, p99 {ms[2]:.3f} ms, max {ms[3]:.2f} ms ({rate} round trips/s) |",
           f"| lockstep hover at 1 kHz, classic CAN, both nodes and candump | {int(lock.group(1)):,} steps in "
           f"{lock.group(2)} s: {lock.group(4)} ms per step, real-time factor {lock.group(3)}; a step costs "
           f"{float(lock.group(4)) / ms[1]:.1f} bare round trips |"]
    out += lockstep_rows(text)
    out += [f"| real-time flight (400 Hz), state -> RawCommand on the bus | {latency} |",
            f"| real-time flight (400 Hz) position RMS | {rms} m |", ""]
    total = find(r"^(\d+) frames over ([0-9.]+) s: (\d+) frames/s$", text, "bus_stats.py total line")
    out += ["Bus budget of that real-time flight (the default configuration; vcan has no bit rate, a real "
            "bus does), from its candump log (`tools/bus_stats.py`):", "", "| message | frames/s |", "|---|--:|"]
    for line in text[total.end():].lstrip("\n").splitlines():  # the per-type lines right after it
        m = re.match(r"^  (\S+) +([0-9.]+) frames/s$", line)
        if not m:
            break
        out.append(f"| `{m.group(1)}` | {m.group(2)} |")
    out.append(f"| **all** ({int(total.group(1)):,} frames in {total.group(2)} s) | **{total.group(3)}** |")
    load = find(r"^bus load at 1 Mbit/s: (.+)$", text, "bus load line").group(1)
    raw = find(r"^RawCommand from node (\d+): ([0-9.]+) Hz$", text, "RawCommand rate line")
    out += ["", f"Bus load at 1 Mbit/s from the frame lengths: {load}. RawCommand from node {raw.group(1)} at "
            f"{raw.group(2)} Hz."]
    busload = re.search(r"^canbusload: (.+)$", text, re.M)
    if busload:
        out.append(f"`canbusload -t -e vcan0@1000000` (can-utils, exact stuff bits) while `canplayer -I` replays "
                   f"that flight's log: {busload.group(1)}.")
    return "\n".join(out)


def agreement(bus_path, sim_path, where):
    with open(bus_path) as f:
        bus = json.load(f)
    with open(sim_path) as f:
        sim = json.load(f)
    out = ["| axis | lockstep SIL over vcan0 | windhover-sim | difference |", "|---|--:|--:|--:|"]
    for name, key, unit, fmt in AXES:
        a, b = bus["rms_error"][key], sim["rms_error"][key]
        diff = f"{(a - b) / b * 100:+.2f} %" if b else "-"
        out.append(f"| {name} RMS | {fmt.format(a)} {unit} | {fmt.format(b)} {unit} | {diff} |")
    out.append(f"| position RMS | {bus['position_rms_error_m']:.4f} m | {sim['position_rms_error_m']:.4f} m | |")
    out += ["", f"{bus['sil']['joined_steps']} controller steps joined to the plant's steps ({where}; "
            "`tools/sil-bench --doc`: `tools/sil-flight --scenario hover --rate-hz 400 --duration-s 12` and "
            "`windhover-sim` with the same options)."]
    return "\n".join(out)


def write_block(begin, end, body):
    path = doc_blocks.home(begin, end)
    with open(path) as f:
        text = f.read()
    with open(path, "w") as f:
        f.write(doc_blocks.replace_block(text, begin, end, body))
    return os.path.relpath(path, doc_blocks.ROOT)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("report")
    p.add_argument("--duration-s", type=float, default=10.0)
    p.add_argument("--agreement", nargs=2, metavar=("BUS_SUMMARY", "SIM_SUMMARY"))
    p.add_argument("--print", action="store_true", help="write the tables to stdout, not into the document")
    a = p.parse_args()
    try:
        with open(a.report) as f:
            text = f.read()
    except OSError as e:
        print(f"sil_bench_doc.py: cannot read {a.report}: {e.strerror}", file=sys.stderr)
        return 2
    try:
        body = tables(text, a.duration_s)
        where = find(r"^== where: (.+)$", text, "'== where:' line").group(1)
        agree = agreement(*a.agreement, where) if a.agreement else None
    except MissingFigure as e:
        print(f"sil_bench_doc.py: {a.report}: {e}; nothing written (rerun tools/sil-bench --doc)", file=sys.stderr)
        return 1
    except (OSError, ValueError, KeyError) as e:
        print(f"sil_bench_doc.py: the agreement summaries {a.agreement}: {e}; nothing written", file=sys.stderr)
        return 1
    if a.print:
        print(body if agree is None else body + "\n\n" + agree)
        return 0
    try:
        print(f"sil_bench_doc.py: wrote the sil-bench tables into {write_block(BEGIN, END, body)}")
        if agree is not None:
            print(f"sil_bench_doc.py: wrote the agreement table into {write_block(AGREE_BEGIN, AGREE_END, agree)}")
    except LookupError as e:
        print(f"sil_bench_doc.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
