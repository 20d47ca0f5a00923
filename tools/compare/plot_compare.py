#!/usr/bin/python3
"""Draws one figure per metric from a windhover-compare folder (its summary.csv).

Each figure has one panel per (airframe, control rate); in a panel the scenarios run along x and
the controllers stand side by side as bars: the mean over the Monte Carlo runs that did not
diverge, with a whisker from the best to the worst run. A cell whose runs all diverged is marked
with an "x" on the axis; one with some diverged runs has the count above its bar.

Usage: /usr/bin/python3 tools/compare/plot_compare.py DIR [--out FIGURE_DIR] [--metrics a,b]
Writes FIGURE_DIR/<metric>.png (default DIR/figures). Needs Debian's python3-matplotlib
(apt-get install -y python3-matplotlib); use /usr/bin/python3, the interpreter it is installed for.
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("plot_compare.py: matplotlib is missing; install it with: "
                     "sudo apt-get install -y python3-matplotlib (and run /usr/bin/python3)\n")
    sys.exit(2)

# metric (summary.csv prefix) -> (title, y label, log scale, scale factor)
METRICS = {
    "position_rms_m": ("3-D position error RMS", "m", True, 1.0),
    "position_max_abs_m": ("largest position error (x, y or z)", "m", True, 1.0),
    "tilt_rms_rad": ("roll/pitch error RMS (against each controller's own reference)", "rad", True, 1.0),
    "yaw_rms_rad": ("yaw error RMS", "rad", True, 1.0),
    "torque_tv_Nm_per_s": ("chattering: total variation of U1+U2+U3 per second", "N m/s", True, 1.0),
    "thrust_tv_N_per_s": ("chattering: total variation of U4 per second", "N/s", True, 1.0),
    "saturated_fraction": ("steps with a saturated mixer axis", "%", False, 100.0),
    "energy_aero_J": ("rotor shaft energy, integral of sum Co*Omega^3", "J", False, 1.0),
    "energy_electric_J": ("electrical energy, integral of sum max(0, u*i)", "J", False, 1.0),
    "dob_rms_roll_Nm": ("roll observer estimation error RMS", "N m", True, 1.0),
    "dob_rms_z_N": ("altitude observer estimation error RMS", "N", True, 1.0),
    "eta_final_roll_Nm": ("final roll switching gain eta_hat", "N m", True, 1.0),
    "eta_final_z_N": ("final altitude switching gain eta_hat", "N", True, 1.0),
    "diverged_fraction": ("runs that diverged", "%", False, 100.0),
}
COLORS = {"asmc-dob": "#1f77b4", "asmc": "#6baed6", "smc": "#d62728", "smc-bl": "#ff9896", "pid": "#2ca02c"}


def read_summary(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.stderr.write(f"plot_compare.py: {path} has no rows\n")
        sys.exit(2)
    for r in rows:
        for key, value in list(r.items()):
            if key in ("scenario", "airframe", "controller", "state_source", "sensors"):
                continue
            r[key] = float(value)
        r["diverged_fraction_mean"] = r["diverged"] / r["runs"]
        r["diverged_fraction_min"] = r["diverged_fraction_max"] = r["diverged_fraction_mean"]
    return rows


def ordered(values):
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def finite(x):
    return x is not None and not math.isnan(x) and not math.isinf(x)


def draw(rows, metric, out_path):
    title, unit, log, scale = METRICS[metric]
    if rows[0].get("state_source") == "estimate":
        title += f", on the estimate ({rows[0].get('sensors')} sensors)"
    airframes = ordered(r["airframe"] for r in rows)
    rates = sorted(set(r["rate_hz"] for r in rows))
    controllers = ordered(r["controller"] for r in rows)
    panels = [(a, hz) for a in airframes for hz in rates if any(r["airframe"] == a and r["rate_hz"] == hz for r in rows)]
    if not any(finite(r[metric + "_mean"]) for r in rows):
        return False
    cols = min(3, len(panels))
    nrows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 3.6 * nrows), squeeze=False)
    width = 0.8 / len(controllers)
    for index, (airframe, hz) in enumerate(panels):
        ax = axes[index // cols][index % cols]
        cells = [r for r in rows if r["airframe"] == airframe and r["rate_hz"] == hz]
        scenarios = ordered(r["scenario"] for r in cells)
        positive = [r[metric + "_min"] * scale for r in cells if finite(r[metric + "_min"]) and r[metric + "_min"] > 0]
        floor = min(positive) / 3 if (log and positive) else 0.0
        labeled = set()
        for k, controller in enumerate(controllers):
            for s, scenario in enumerate(scenarios):
                match = [r for r in cells if r["scenario"] == scenario and r["controller"] == controller]
                if not match:
                    continue
                r = match[0]
                x = s - 0.4 + width * (k + 0.5)
                mean, lo, hi = (r[metric + suffix] * scale for suffix in ("_mean", "_min", "_max"))
                if not finite(mean) or (log and mean <= 0):
                    if r["diverged"] == r["runs"] and metric != "diverged_fraction":
                        ax.plot([x], [floor if log else 0.0], marker="x", color=COLORS.get(controller, "k"),
                                markersize=7, clip_on=False)
                    continue
                ax.bar(x, mean, width, color=COLORS.get(controller, None),
                       label=None if controller in labeled else controller)
                labeled.add(controller)
                if finite(lo) and finite(hi) and hi > lo:
                    ax.errorbar([x], [mean], yerr=[[mean - lo], [hi - mean]], fmt="none", ecolor="k",
                                elinewidth=0.8, capsize=2)
                if 0 < r["diverged"] < r["runs"] and metric != "diverged_fraction":
                    ax.annotate(f"{int(r['diverged'])}/{int(r['runs'])}", (x, hi if finite(hi) else mean),
                                fontsize=6, ha="center", va="bottom", rotation=90)
        ax.set_xticks(range(len(scenarios)))
        ax.set_xticklabels(scenarios, rotation=35, ha="right", fontsize=8)
        if log and positive:
            ax.set_yscale("log")
            ax.set_ylim(bottom=floor)
        ax.set_ylabel(unit)
        ax.set_title(f"{airframe}, {hz:g} Hz", fontsize=10)
        ax.grid(True, axis="y", alpha=0.3, which="both")
    for index in range(len(panels), nrows * cols):
        axes[index // cols][index % cols].set_visible(False)
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="upper right", ncol=len(labels), fontsize=8)
    fig.suptitle(title + "  (mean over runs, whisker best-worst; x: all runs diverged)", fontsize=10, x=0.01,
                 ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    fig.savefig(out_path, dpi=80)
    plt.close(fig)
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="a windhover-compare output folder (with summary.csv)")
    parser.add_argument("--out", help="folder for the PNGs (default DIR/figures)")
    parser.add_argument("--metrics", help="comma-separated subset of: " + ", ".join(METRICS))
    args = parser.parse_args()
    summary = os.path.join(args.dir, "summary.csv")
    if not os.path.isfile(summary):
        sys.stderr.write(f"plot_compare.py: {summary} not found; run windhover-compare --out {args.dir} first "
                         "(a shard has no summary.csv: merge the shards)\n")
        return 2
    metrics = list(METRICS)
    if args.metrics:
        metrics = args.metrics.split(",")
        unknown = [m for m in metrics if m not in METRICS]
        if unknown:
            sys.stderr.write(f"plot_compare.py: --metrics: unknown {', '.join(unknown)}; allowed: "
                             f"{', '.join(METRICS)}\n")
            return 2
    out_dir = args.out or os.path.join(args.dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    rows = read_summary(summary)
    written = []
    for metric in metrics:
        path = os.path.join(out_dir, metric + ".png")
        if draw(rows, metric, path):
            written.append(path)
    sys.stderr.write(f"plot_compare.py: wrote {len(written)} figures to {out_dir}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
