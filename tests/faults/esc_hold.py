#!/usr/bin/env python3
"""How long the simulated ESCs held the controller's last command before they stopped, read off
the plant's log (tests/sil/sil_bus_test.sh esc-stop, tests/faults/faults_test.sh restart).

  esc_hold.py PLANT_LOG MAX_HOLD_S [--last-command-after-s T] [--rotors-stop]

While the controller flies every step brings a new command; once it is dead the ESCs hold the
last one (the same throttle row after row) for their 100 ms timeout, then stop (all zero). A stop
without that hold would mean the controller had stopped them itself (a failsafe before the kill).
The hold must be 0.095 s to MAX_HOLD_S: the log has the plant's step times while the timeout runs
on the wall clock, so a node that stalls around the kill lengthens it (the callers say by how
much). --last-command-after-s: the held command came at or after T s (the controller flew until
its kill). --rotors-stop: every rotor is below 50 rad/s in the log's last row.
"""
import argparse
import csv
import sys


def main():
    p = argparse.ArgumentParser()
    p.add_argument("plant_log")
    p.add_argument("max_hold_s", type=float)
    p.add_argument("--last-command-after-s", type=float)
    p.add_argument("--rotors-stop", action="store_true")
    a = p.parse_args()
    rows = list(csv.DictReader(open(a.plant_log)))
    thr = lambda r: tuple(float(r[f"throttle{i}"]) for i in range(1, 5))
    t = lambda r: float(r["t_s"])
    flying = [i for i, r in enumerate(rows) if max(thr(r)) > 0.3]
    if not flying:
        sys.exit("esc_hold.py: the motors never ran")
    off = next((i for i in range(flying[-1], len(rows)) if max(thr(rows[i])) == 0.0), None)
    if off is None:
        sys.exit("esc_hold.py: throttle never returned to 0 after the controller died")
    hold = off - 1
    while hold > 0 and thr(rows[hold - 1]) == thr(rows[off - 1]):
        hold -= 1
    held_s = t(rows[off]) - t(rows[hold])
    print(f"  the ESCs held the last command from t={t(rows[hold]):.4f} s and stopped at "
          f"t={t(rows[off]):.4f} s ({held_s * 1000:.1f} ms; ESC timeout 100 ms)")
    failed = []
    if a.last_command_after_s is not None and t(rows[hold]) < a.last_command_after_s:
        failed.append(f"the last command came at t={t(rows[hold])} s, before {a.last_command_after_s} s")
    if not 0.095 <= held_s <= a.max_hold_s:
        failed.append(f"held {held_s:.4f} s, expected 0.095 to {a.max_hold_s} s")
    if a.rotors_stop:
        w_end = max(float(rows[-1][f"omega{i}"]) for i in range(1, 5))
        if w_end >= 50.0:
            failed.append(f"rotors still at {w_end} rad/s at the end")
    if failed:
        sys.exit("esc_hold.py: " + "; ".join(failed))


if __name__ == "__main__":
    main()
