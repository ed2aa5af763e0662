#!/usr/bin/env python3
"""Thesis Figs. 5.6 / 5.7 (panel a: the mean joint error against time; b: the wrist's error, the
palm's joint of the 21; c: the index tip's) from the runs of scripts/reproduce-str-sequences.sh in
OUT, for each sequence S in B, C:
  S-str-ik.eval.json, S-str-ik-refined.eval.json   `handforge eval --json --per-frame`
  S-tracker*/report/metrics.json                   `handforge annotate report` (per_frame error_mm,
                                                    joint_errors_mm)
  S-rendered/frames.jsonl                          the frames as generated (where a segment starts)
Writes PNG_DIR/fig5_6_sequence_b.png and fig5_7_sequence_c.png and prints, as Markdown, one table
row per sequence and method (mean error, the wrist's and the index tip's mean errors, frames without an
estimate, frames over the threshold, and
the longest stretch of frames over it: where a method drifts and whether it comes back) and, for a
sequence of several segments, the mean error per segment with the view and distance jump at its
start.
A frame without an estimate counts as over the threshold and is left out of the means.
Usage: str-sequence-plots.py OUT PNG_DIR THRESHOLD_MM  (needs python3-matplotlib)"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# (run, label): a tracker run's annotate report in OUT/S-RUN/report, an estimator's eval in
# OUT/S-RUN.eval.json; a run missing for a sequence is left out of its plot and tables.
METHODS = [("tracker", "PSO tracker from the true first pose"),
           ("tracker-64x25", "the same, FORTH's swarm (64 x 25)"),
           ("str-ik", "STR"),
           ("str-ik-refined", "STR + kinematic refinement")]
# (panel title, joint index in the 21 canonical joints, None = the mean over all of them).
PANELS = [("(a) mean joint error", None), ("(b) wrist", 0), ("(c) index tip", 8)]
FIGURES = {"B": ("fig5_6_sequence_b.png", "Fig. 5.6: sequence B (1000 frames, smooth)"),
           "C": ("fig5_7_sequence_c.png", "Fig. 5.7: sequence C (240 frames, abrupt view and scale changes)")}


def run_file(out, seq, method):
    if method.startswith("tracker"):
        return f"{out}/{seq}-{method}/report/metrics.json"
    return f"{out}/{seq}-{method}.eval.json"


def errors(out, seq, method, ids, joint=None):
    """Per frame of ids, the mean joint error (mm) or, given a joint index, that joint's error; None
    where the method gave no estimate."""
    key = "error_mm" if method.startswith("tracker") else "mean_error_mm"

    def error(r):
        if joint is None or r["joint_errors_mm"] is None:
            return r[key]
        return r["joint_errors_mm"][joint]

    by_id = {r["frame"]: error(r) for r in json.load(open(run_file(out, seq, method)))["per_frame"]}
    return [by_id.get(i) for i in ids]


def rendered_frames(out, seq):
    return [json.loads(line) for line in open(f"{out}/{seq}-rendered/frames.jsonl")]


def segment_starts(frames):
    return [i for i, f in enumerate(frames) if f["frame_in_sequence"] == 0]


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else math.nan


def longest_stretch_over(errs, threshold):
    """(first, last) frame of the longest run of frames over threshold (the first such run on a
    tie), None when no frame is over: where a method drifts, and whether it comes back."""
    best, start = None, None
    for i, e in enumerate(errs + [0.0]):  # the sentinel closes a run that lasts to the end
        if e is None or e > threshold:
            start = i if start is None else start
        elif start is not None:
            if best is None or i - start > best[1] - best[0] + 1:
                best = (start, i - 1)
            start = None
    return best


def stretch_text(stretch, frames):
    if stretch is None:
        return "none"
    first, last = stretch
    end = "to the end" if last == frames - 1 else f"within again at {last + 1}"
    return f"{first}-{last} ({last - first + 1} frames), {end}"


def plot(out, seq, ids, methods, starts, threshold, path):
    name, title = FIGURES[seq]
    fig, axes = plt.subplots(len(PANELS), 1, figsize=(9, 2.6 * len(PANELS)), sharex=True)
    for ax, (panel, joint) in zip(axes, PANELS):
        for method, label in methods:
            errs = errors(out, seq, method, ids, joint)
            ax.plot(range(len(ids)), [math.nan if e is None else e for e in errs], label=label, linewidth=1)
        for s in starts[1:]:
            ax.axvline(s, color="grey", linestyle=":", linewidth=0.8)
        ax.axhline(threshold, color="black", linestyle="--", linewidth=0.6)
        ax.set_ylabel("error (mm)")
        ax.set_ylim(0, 200)
        ax.set_xlim(0, len(ids) - 1)
        ax.set_title(panel, fontsize=9, loc="left")
    axes[-1].set_xlabel("frame")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle(title + (", dotted: segment starts" if len(starts) > 1 else ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(path, name), dpi=110)
    plt.close(fig)


def jump(a, b):
    """View (sum of |d roll|, |d pitch|, |d yaw|, |d in-plane|, degrees) and palm distance (mm) change."""
    view = sum(abs(b["view"][k] - a["view"][k]) for k in ("roll", "pitch", "yaw", "inplane"))
    return view, 1000 * (b["palm"]["depth_m"] - a["palm"]["depth_m"])


def report(out, seq, threshold, png_dir):
    ids = [json.loads(line)["id"] for line in open(f"{out}/{seq}/frames.jsonl")]
    methods = [(m, label) for m, label in METHODS if os.path.exists(run_file(out, seq, m))]
    series = [errors(out, seq, m, ids) for m, _ in methods]
    frames = rendered_frames(out, seq)
    starts = segment_starts(frames)
    plot(out, seq, ids, methods, starts, threshold, png_dir)
    for (method, label), errs in zip(methods, series):
        over = sum(e is None or e > threshold for e in errs)
        missing = sum(e is None for e in errs)
        stretch = stretch_text(longest_stretch_over(errs, threshold), len(errs))
        joints = " | ".join(f"{mean(errors(out, seq, method, ids, j)):.1f} mm" for _, j in PANELS[1:])
        print(f"| {seq} | {label} | {mean(errs):.1f} mm | {joints} | {missing} | {100 * over / len(errs):.1f} % | {stretch} |")
    if len(starts) > 1:
        print(f"\n| {seq} segment | frames | view / distance jump at its start | "
              + " | ".join(label for _, label in methods) + " |")
        print("|---" * (3 + len(methods)) + "|")
        for k, s in enumerate(starts):
            e = starts[k + 1] if k + 1 < len(starts) else len(ids)
            j = "" if s == 0 else "%.0f deg / %+.0f mm" % jump(frames[s - 1], frames[s])
            print(f"| {k} | {s}-{e - 1} | {j} | " + " | ".join(f"{mean(errs[s:e]):.1f}" for errs in series) + " |")
    print()


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: str-sequence-plots.py OUT PNG_DIR THRESHOLD_MM")
    out, png_dir, threshold = sys.argv[1], sys.argv[2], float(sys.argv[3])
    os.makedirs(png_dir, exist_ok=True)
    joints = " | ".join(panel[4:] for panel, _ in PANELS[1:])
    print(f"| sequence | method | mean error | {joints} | frames without an estimate | frames over {threshold:g} mm | "
          f"longest stretch over {threshold:g} mm |")
    print("|---" * (6 + len(PANELS) - 1) + "|")
    for seq in FIGURES:
        report(out, seq, threshold, png_dir)


if __name__ == "__main__":
    main()
