#!/usr/bin/env python3
"""Plots of the HSO search sweeps (thesis Fig. 7.8) from `handforge eval --json` runs named
m<M>-n<N>.json in one folder (scripts/reproduce-hso.sh writes them):
  fig7_8a.png  mean error against time per frame, one line per M (the thesis: M = 1 and M = 30)
  fig7_8b.png  mean error over the M x N grid
and prints the runs as a Markdown table. Time per frame is the eval's wall time x threads / frames.
Usage: hso-sweep-plots.py SWEEP_DIR PNG_DIR  (needs matplotlib: apt-get install python3-matplotlib)"""
import glob
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load_runs(folder):
    runs = {}
    for path in glob.glob(os.path.join(folder, "m*-n*.json")):
        m = re.fullmatch(r"m(\d+)-n(\d+)\.json", os.path.basename(path))
        if not m:
            continue
        with open(path) as f:
            j = json.load(f)
        ms_per_frame = 1000.0 * j["seconds"] * j["threads"] / j["frames"]
        runs[(int(m.group(1)), int(m.group(2)))] = (j["mean_error_mm"], ms_per_frame, j["frames"])
    if not runs:
        sys.exit(f"hso-sweep-plots.py: {folder}: no m<M>-n<N>.json runs")
    return runs


def plot_time(runs, path, lines):
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    for m in lines:
        pts = sorted((t, e, n) for (mm, n), (e, t, _) in runs.items() if mm == m)
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=f"M = {m}")
        for t, e, n in pts:
            ax.annotate(f"N={n}", (t, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("time per frame (ms, one core)")
    ax.set_ylabel("mean joint error (mm, eq. 4.2)")
    ax.set_title("HSO: error against time (thesis Fig. 7.8a)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)


def plot_grid(runs, path, ms, ns):
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    for m in ms:
        pts = sorted((n, runs[(m, n)][0]) for n in ns if (m, n) in runs)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=f"M = {m}")
    ax.set_xscale("log")
    ax.set_xticks(ns)
    ax.set_xticklabels([str(n) for n in ns])
    ax.set_xlabel("full hypotheses N (golden energy)")
    ax.set_ylabel("mean joint error (mm, eq. 4.2)")
    ax.set_title("HSO: error over M x N (thesis Fig. 7.8b)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)


def main(args):
    if len(args) != 2:
        sys.exit(__doc__)
    runs = load_runs(args[0])
    os.makedirs(args[1], exist_ok=True)
    grid_ms = sorted({m for m, n in runs if sum(1 for mm, _ in runs if mm == m) > 1})
    grid_ns = sorted({n for m, n in runs})
    plot_time(runs, os.path.join(args[1], "fig7_8a.png"), [1, 30])
    plot_grid(runs, os.path.join(args[1], "fig7_8b.png"), grid_ms, grid_ns)
    print("| M | N | mean error (mm) | time per frame (ms, one core) | frames |")
    print("|---|---|---|---|---|")
    for (m, n), (e, t, frames) in sorted(runs.items()):
        print(f"| {m} | {n} | {e:.1f} | {t:.1f} | {frames} |")


if __name__ == "__main__":
    main(sys.argv[1:])
