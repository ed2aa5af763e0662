#!/usr/bin/env python3
"""Plot of HSO over rotation clusters (thesis Fig. 7.11) from `handforge eval --json` runs named
<variant>-n<N>.json in one folder (scripts/reproduce-hso-rotations.sh writes them; variants
"truth" = conditioned on the true rotation cluster, "classifier" = on the rotation classifier's
posterior, "plain" = one hsf for all rotations, K = 1):
  fig7_11.png  mean error against time per frame, one line per variant, N along each line
and prints the runs as a Markdown table. Time per frame is the eval's wall time x threads / frames.
Usage: hso-rotation-plots.py SWEEP_DIR PNG_DIR  (needs matplotlib: apt-get install python3-matplotlib)"""
import glob
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"truth": "HSO, true rotation cluster", "classifier": "HSO, rotation classifier",
          "plain": "HSO, one hsf (K = 1)"}


def load_runs(folder):
    runs = {}
    for path in glob.glob(os.path.join(folder, "*-n*.json")):
        m = re.fullmatch(r"(truth|classifier|plain)-n(\d+)\.json", os.path.basename(path))
        if not m or os.path.getsize(path) == 0:  # an unfinished run
            continue
        with open(path) as f:
            j = json.load(f)
        ms_per_frame = 1000.0 * j["seconds"] * j["threads"] / j["frames"]
        runs[(m.group(1), int(m.group(2)))] = (j["mean_error_mm"], ms_per_frame, j["frames"])
    if not runs:
        sys.exit(f"hso-rotation-plots.py: {folder}: no <variant>-n<N>.json runs")
    return runs


def plot(runs, path):
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    for variant, label in LABELS.items():
        pts = sorted((t, e, n) for (v, n), (e, t, _) in runs.items() if v == variant)
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=label)
        for t, e, n in pts:
            ax.annotate(f"N={n}", (t, e), textcoords="offset points", xytext=(3, 3), fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("time per frame (ms, one thread)")
    ax.set_ylabel("mean joint error (mm)")
    ax.set_title("HSO over the full sphere of rotations (Fig. 7.11)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    runs = load_runs(sys.argv[1])
    os.makedirs(sys.argv[2], exist_ok=True)
    plot(runs, os.path.join(sys.argv[2], "fig7_11.png"))
    print("| variant | N | mean error (mm) | time per frame (ms, one thread) | frames |")
    print("|---|---|---|---|---|")
    for variant in LABELS:
        for (v, n), (e, t, frames) in sorted(runs.items(), key=lambda r: (r[0][0], r[0][1])):
            if v == variant:
                print(f"| {LABELS[v]} | {n} | {e:.1f} | {t:.1f} | {frames} |")


if __name__ == "__main__":
    main()
