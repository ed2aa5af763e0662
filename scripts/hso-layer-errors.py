#!/usr/bin/env python3
"""Mean joint error of `handforge eval --json` runs grouped by the HSF layer that places each
joint (thesis Algorithm 8, estimator/hsf/kinematic_nodes.h): layer 1 the wrist, layer 2 the five
finger roots (thumb CMC, MCPs), layer 3 the next joint of each finger, layer 4 the last two.
Usage: hso-layer-errors.py NAME=EVAL.json ...   (prints a Markdown table)"""
import json
import sys

LAYERS = {
    "layer 1 (wrist)": ["wrist"],
    "layer 2 (finger roots)": ["thumb_cmc", "index_mcp", "middle_mcp", "ring_mcp", "little_mcp"],
    "layer 3 (next joint)": ["thumb_mcp", "index_pip", "middle_pip", "ring_pip", "little_pip"],
    "layer 4 (last two)": ["thumb_ip", "thumb_tip", "index_dip", "index_tip", "middle_dip", "middle_tip",
                           "ring_dip", "ring_tip", "little_dip", "little_tip"],
}


def main(args):
    if not args:
        sys.exit(__doc__)
    runs = []
    for arg in args:
        name, sep, path = arg.rpartition("=")
        if not sep:
            sys.exit(f"hso-layer-errors.py: '{arg}': expected NAME=EVAL.json")
        with open(path) as f:
            runs.append((name, json.load(f)))
    print("| run | " + " | ".join(LAYERS) + " | all joints |")
    print("|---|" + "---|" * (len(LAYERS) + 1))
    for name, run in runs:
        joints = {j["name"]: j["mean_error_mm"] for j in run["joints"]}
        cells = [sum(joints[j] for j in names) / len(names) for names in LAYERS.values()]
        print(f"| {name} | " + " | ".join(f"{c:.1f}" for c in cells) + f" | {run['mean_error_mm']:.1f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
