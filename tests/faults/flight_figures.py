#!/usr/bin/env python3
"""Reads one fault flight's folder (written by faults_test.sh) and prints its figures as JSON.

  flight_figures.py DIR

DIR holds fc.txt and plant.txt (the nodes' stderr with their exit reports), fc_log.csv and
plant_log.csv (their logs), and when present bridge.json (windhover-faultbridge --stats),
summary.json (windhover-sil-report) and bus0.log (candump -L on the controller's side).
Every figure is parsed from what the programs print; a report line that is missing is an error
(the program did not finish its exit report), never a silent zero.
"""
import csv
import json
import os
import re
import sys


def read(path):
    with open(path, errors="replace") as f:
        return f.read()


def need(pattern, text, what):
    m = re.search(pattern, text)
    if m is None:
        raise SystemExit(f"flight_figures.py: no {what} in the report:\n{text[-1500:]}")
    return m


def fc_figures(text):
    f = {}
    m = need(r"exit after (\d+) steps; mode (\w+)(?: \(reason: ([^)]*)\))?", text, "windhover-fc exit line")
    f["steps"], f["mode"], f["failsafe_reason"] = int(m[1]), m[2], m[3] or ""
    m = need(r"safety: (\d+) samples rejected, (\d+) repeated, (\d+) arm refusals \(last: ([^)]*)\), (\d+) failsafes",
             text, "safety line")
    f["rejected"], f["repeated"], f["arm_refusals"], f["failsafes"] = int(m[1]), int(m[2]), int(m[3]), int(m[5])
    m = need(r"execution us min/mean/p99/max ([\d.]+)/([\d.]+)/([\d.]+)/([\d.]+); period error us "
             r"min/mean/p99/max ([\d.]+)/([\d.]+)/([\d.]+)/([\d.]+); (\d+) overruns", text, "loop line")
    f["exec_p99_us"], f["exec_max_us"] = float(m[3]), float(m[4])
    f["period_error_p99_us"], f["period_error_max_us"], f["overruns"] = float(m[7]), float(m[8]), int(m[9])
    m = need(r"node: (\d+) states, (\d+) esc\.Status, (\d+) RawCommand sent, (\d+) untrusted, (\d+) undecodable",
             text, "node line")
    f["states"], f["esc_status"], f["raw_sent"], f["untrusted"], f["undecodable"] = map(int, m.groups())
    m = need(r"dronecan rx: (\d+) delivered([^\n]*)", text, "dronecan rx line")
    f["rx_delivered"] = int(m[1])
    f["rx_rejected"] = {k: int(v) for v, k in re.findall(r", (\d+) (\w+)", m[2])}
    m = need(r"can: tx (\d+) ok, (\d+) dropped, (\d+) errors; rx (\d+) ok, (\d+) overflow, (\d+) errors", text,
             "can line")
    f["can_tx_dropped"], f["can_rx_ok"], f["can_rx_overflow"] = int(m[2]), int(m[4]), int(m[5])
    return f


def plant_figures(text):
    m = need(r"windhover-plant: (\d+) steps \(([\d.]+) s\)(, stopped: [^;]*)?; RawCommand (\d+) \((\d+) short, (\d+) "
             r"negative\), command timeouts (\d+), untrusted (\d+), undecodable (\d+); frames sent (\d+), dropped (\d+); "
             r"dronecan rx delivered (\d+), rejected (\d+)", text, "windhover-plant exit line")
    return {"steps": int(m[1]), "stopped": (m[3] or "")[len(", stopped: "):], "raw_commands": int(m[4]),
            "short_commands": int(m[5]), "command_timeouts": int(m[7]), "untrusted": int(m[8]),
            "undecodable": int(m[9]), "rx_delivered": int(m[12]), "rx_rejected": int(m[13])}


def log_figures(path):
    """Rows, whether every line is whole (as many fields as the header), the last sequence."""
    with open(path, newline="") as f:
        text = f.read()
    lines = text.split("\n")
    whole_end = text.endswith("\n")
    rows = list(csv.reader(lines[:-1] if whole_end else lines))
    header, body = rows[0], rows[1:]
    bad = sum(1 for r in body if len(r) != len(header))
    seq = header.index("seq")
    return header, body, {"rows": len(body), "partial_lines": bad + (0 if whole_end else 1),
                          "last_seq": int(body[-1][seq]) if body and len(body[-1]) == len(header) else -1}


def main():
    d = sys.argv[1]
    out = {"fc": fc_figures(read(os.path.join(d, "fc.txt"))),
           "plant": plant_figures(read(os.path.join(d, "plant.txt")))}
    _, _, out["fc_log"] = log_figures(os.path.join(d, "fc_log.csv"))
    header, body, out["plant_log"] = log_figures(os.path.join(d, "plant_log.csv"))
    t, thr = header.index("t_s"), [header.index(f"throttle{i}") for i in range(1, 5)]
    whole = [r for r in body if len(r) == len(header)]
    out["plant_log"]["max_throttle"] = max((max(float(r[i]) for i in thr) for r in whole), default=0.0)
    # When the ESCs last ran (throttle above 0), in plant time.
    running = [float(r[t]) for r in whole if max(float(r[i]) for i in thr) > 0.0]
    out["plant_log"]["last_running_t_s"] = running[-1] if running else -1.0
    out["plant_log"]["end_t_s"] = float(whole[-1][t]) if whole else -1.0
    if os.path.exists(os.path.join(d, "bridge.json")):
        out["bridge"] = json.load(open(os.path.join(d, "bridge.json")))
    if os.path.exists(os.path.join(d, "summary.json")):
        s = json.load(open(os.path.join(d, "summary.json")))
        out["summary"] = {"position_rms_m": s["position_rms_error_m"], "diverged": s["diverged"],
                          "interrupted": s.get("interrupted"), "joined_steps": s["sil"]["joined_steps"],
                          "plant_steps": s["sil"]["plant_steps"],
                          "held_steps": s["sil"]["steps_without_a_new_command"],
                          "max_abs_error": s["max_abs_error"]}
    # Position tracking over the flight after its first second and a half (the take-off
    # transient), from windhover-sil-report's joined log: the hover scenario's own metrics start
    # at 5 s, later than these short flights reach.
    joined = os.path.join(d, "log.csv")
    if os.path.exists(joined):
        with open(joined, newline="") as f:
            rows = list(csv.DictReader(f))
        window = [r for r in rows if float(r["t_s"]) >= 1.5]
        if window:
            sq = [sum((float(r[f"{a}_m"]) - float(r[f"{a}_ref_m"])) ** 2 for a in "xyz") for r in window]
            out["tracking"] = {"position_rms_m": (sum(sq) / len(sq)) ** 0.5, "max_error_m": max(sq) ** 0.5,
                               "window_s": float(window[-1]["t_s"]) - float(window[0]["t_s"])}
        out["longest_hold_ms"] = longest_hold_ms(rows)
    json.dump(out, sys.stdout, indent=1)
    print()


def longest_hold_ms(rows):
    """The longest time, in plant time, that the plant flew one rotor command: how long the
    vehicle was left without a new command, whoever was late (a lost or delayed state, a stalled
    controller, a command lost on the way)."""
    cmd = [f"omega{i}_cmd_rad_s" for i in range(1, 5)]
    longest, start, held = 0.0, None, None
    for r in rows:
        t, c = float(r["t_s"]), tuple(r[k] for k in cmd)
        if c != held:
            start, held = t, c
        longest = max(longest, t - start)
    return round(longest * 1e3, 3)



if __name__ == "__main__":
    main()
