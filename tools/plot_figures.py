#!/usr/bin/python3
"""Draws the paper's figures 2-11 from a Windhover run folder (log.csv, summary.json).

  fig02_roll_disturbance.png   F1 and its estimate        fig06_roll.png      roll and its reference
  fig03_pitch_disturbance.png  F2 and its estimate        fig07_pitch.png     pitch and its reference
  fig04_yaw_disturbance.png    F3 and its estimate        fig08_yaw.png       yaw and its reference
  fig05_position_disturbance.png F4..F6 and estimates     fig09_altitude.png  z and its reference
                                                          fig10_x.png, fig11_y.png

Usage: tools/plot_figures.py RUN_DIR [--out DIR]
Needs Debian's python3-matplotlib (apt-get install -y python3-matplotlib); it uses /usr/bin/python3
because that is the interpreter Debian's matplotlib is installed for.
"""
import argparse
import csv
import json
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("plot_figures.py: matplotlib is missing; install it with: "
                     "sudo apt-get install -y python3-matplotlib\n")
    sys.exit(2)


class InputError(Exception):
    """A run folder this script cannot draw from; the message says what and how to fix it."""


# Every column the figures read.
REQUIRED_COLUMNS = ["t_s", "F1_Nm", "F1_hat_Nm", "F2_Nm", "F2_hat_Nm", "F3_Nm", "F3_hat_Nm", "F4_N", "F4_hat_N",
                    "F5_N", "F5_hat_N", "F6_N", "F6_hat_N", "roll_rad", "roll_ref_rad", "pitch_rad", "pitch_ref_rad",
                    "yaw_rad", "yaw_ref_rad", "z_m", "z_ref_m", "x_m", "x_ref_m", "y_m", "y_ref_m"]


def read_log(path):
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if not header:
                raise InputError(f"{path} is empty; run windhover-sim again (was it stopped before it wrote anything?)")
            missing = [c for c in REQUIRED_COLUMNS if c not in header]
            if missing:
                raise InputError(f"{path} lacks the column(s) {', '.join(missing)}: is it a windhover-sim "
                                 "log.csv (or windhover-sil-report's)?")
            columns = {name: [] for name in header}
            for line_no, row in enumerate(reader, start=2):
                if len(row) != len(header):
                    sys.stderr.write(f"plot_figures.py: {path}:{line_no}: {len(row)} fields, expected "
                                     f"{len(header)}; the row is skipped\n")
                    continue
                try:
                    values = [float(value) for value in row]
                except ValueError:
                    raise InputError(f"{path}:{line_no}: a field is not a number; the file is damaged, "
                                     "write it again with windhover-sim") from None
                for name, value in zip(header, values):
                    columns[name].append(value)
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}") from None
    except UnicodeDecodeError:
        raise InputError(f"{path} is not a text file; give the folder windhover-sim --out wrote") from None
    return columns


def read_summary(path):
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"cannot read {path}: {e}; remove it or run windhover-sim again") from None
    keys = ("scenario", "airframe", "gains", "fidelity", "control_rate_hz")
    if not isinstance(summary, dict) or any(k not in summary for k in keys):
        raise InputError(f"{path} is not a windhover-sim summary (it needs {', '.join(keys)})")
    return summary


def title_suffix(summary):
    if not summary:
        return ""
    return (f"\n{summary['scenario']} on {summary['airframe']}, gains {summary['gains']}, "
            f"{summary['fidelity']} plant, {summary['control_rate_hz']:.0f} Hz")


def two_lines(log, out_path, title, truth, estimate, truth_label, estimate_label, ylabel, suffix):
    fig, ax = plt.subplots(figsize=(8, 4.2))
    ax.plot(log["t_s"], log[truth], label=truth_label, linewidth=1.4)
    ax.plot(log["t_s"], log[estimate], "--", label=estimate_label, linewidth=1.2)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title + suffix)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def position_disturbance(log, out_path, suffix):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, (axis, f, fh) in zip(axes, [("z", "F4_N", "F4_hat_N"), ("x", "F5_N", "F5_hat_N"),
                                        ("y", "F6_N", "F6_hat_N")]):
        ax.plot(log["t_s"], log[f], label=f"F ({axis})", linewidth=1.4)
        ax.plot(log["t_s"], log[fh], "--", label=f"F_hat ({axis})", linewidth=1.2)
        ax.set_ylabel(f"{axis} force (N)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("Fig. 5: disturbance estimation of position" + suffix)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", help="folder with log.csv (and summary.json) written by windhover-sim")
    parser.add_argument("--out", help="folder for the PNG files (default: RUN_DIR)")
    args = parser.parse_args()
    try:
        return draw(args)
    except InputError as e:
        sys.stderr.write(f"plot_figures.py: {e}\n")
        return 2


def draw(args):
    if not os.path.isdir(args.run_dir):
        raise InputError(f"{args.run_dir} is not a folder; give the folder windhover-sim --out wrote")
    log_path = os.path.join(args.run_dir, "log.csv")
    if not os.path.isfile(log_path):
        raise InputError(f"{log_path} not found; run windhover-sim --out {args.run_dir} first "
                         "(with --log-rate-hz above 0)")
    summary = read_summary(os.path.join(args.run_dir, "summary.json"))
    log = read_log(log_path)
    if not log["t_s"]:
        raise InputError(f"{log_path} has no rows")
    out = args.out or args.run_dir
    if os.path.exists(out) and not os.path.isdir(out):
        raise InputError(f"--out {out} exists and is not a folder")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise InputError(f"cannot create --out {out}: {e.strerror}") from None
    if not os.access(out, os.W_OK):
        raise InputError(f"cannot write to {out}; give --out a folder you can write to")
    s = title_suffix(summary)
    figures = [
        ("fig02_roll_disturbance.png", "Fig. 2: disturbance estimation of roll", "F1_Nm", "F1_hat_Nm",
         "F1", "F1_hat", "torque (N m)"),
        ("fig03_pitch_disturbance.png", "Fig. 3: disturbance estimation of pitch", "F2_Nm", "F2_hat_Nm",
         "F2", "F2_hat", "torque (N m)"),
        ("fig04_yaw_disturbance.png", "Fig. 4: disturbance estimation of yaw", "F3_Nm", "F3_hat_Nm",
         "F3", "F3_hat", "torque (N m)"),
        ("fig06_roll.png", "Fig. 6: roll angle", "roll_rad", "roll_ref_rad", "roll", "reference", "angle (rad)"),
        ("fig07_pitch.png", "Fig. 7: pitch angle", "pitch_rad", "pitch_ref_rad", "pitch", "reference", "angle (rad)"),
        ("fig08_yaw.png", "Fig. 8: yaw angle", "yaw_rad", "yaw_ref_rad", "yaw", "reference", "angle (rad)"),
        ("fig09_altitude.png", "Fig. 9: altitude", "z_m", "z_ref_m", "z", "reference", "altitude (m)"),
        ("fig10_x.png", "Fig. 10: x tracking", "x_m", "x_ref_m", "x", "reference", "x (m)"),
        ("fig11_y.png", "Fig. 11: y tracking", "y_m", "y_ref_m", "y", "reference", "y (m)"),
    ]
    written = []
    for name, title, truth, est, tl, el, yl in figures:
        two_lines(log, os.path.join(out, name), title, truth, est, tl, el, yl, s)
        written.append(name)
    position_disturbance(log, os.path.join(out, "fig05_position_disturbance.png"), s)
    written.append("fig05_position_disturbance.png")
    print(f"wrote {len(written)} figures to {out}: " + ", ".join(sorted(written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
