#!/usr/bin/env bash
# Thesis Figs. 5.6 / 5.7 on the STR stand-in, written up in docs/reproduction/str.md ("Figs. 5.6 /
# 5.7"): joint error over time on two test sequences of the stand-in's real domain, for STR, STR +
# kinematic refinement and a tracking baseline, the annotator's PSO tracker started from the true
# first pose (standing in for FORTH). Needs scripts/reproduce-str.sh's output in $STR (read only:
# its models and its real test frames, whose generator config the sequences reuse) and a release
# build; writes to $OUT.
#   B  1000 frames, one smooth sequence (the generator's sequence mode, as the annotator's study B);
#   C  240 frames: the generator starts a new smooth sequence every 40 frames, each from its own
#      random viewpoints and distances; the ICVL export and import join the six into one sequence,
#      so the view and the scale jump every 40 frames (one hand shape throughout, see below).
# Both are the real test frames' config (their hand, the LibHand rig unless reproduce-str.sh ran
# with R_MESH=default; structured-light sensor, viewpoint grid, 0.45-0.75 m, forearm, background
# plane in 70 % of the sequences) with seeds of their own, exported to the ICVL layout and imported
# back: depth and joints only, as the real test frames.
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HANDFORGE:-build/release/handforge}
STR=${STR:-out/str}
OUT=${OUT:-out/str-sequences}
THREADS=${THREADS:-2}
mkdir -p "$OUT"

sequence() {  # sequence NAME SEED FRAMES SEGMENT_FRAMES: rendered, exported to the ICVL layout, imported back
  local name=$1
  [ -f "$OUT/$name/dataset.json" ] && return
  python3 - "$STR/real-test-rendered/dataset.json" "$OUT/$name.json" "$2" "$3" "$4" <<'PY'
import json, sys
source, target, seed, frames, segment = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:])
config = json.load(open(source))["generator"]
config.update(seed=seed, count=frames)
config["sampling"]["sequence"].update(enabled=True, frames=segment)
# The generator draws one hand shape per sequence: a sequence cut into segments would change the
# subject at every cut. Each shape range is pinned to its middle (one person, as a capture is; a
# rig has one shape, and its config does not vary it).
if segment < frames:
    shape = config["sampling"]["shape"]
    for key in ("hand_length_m", "hand_width_m", "finger_length_delta_m", "palm_delta_m"):
        middle = sum(shape[key]) / 2
        shape[key] = [middle, middle]
json.dump(config, open(target, "w"), indent=1)
PY
  $H generate --config "$OUT/$name.json" --threads "$THREADS" --out "$OUT/$name-rendered" --quiet
  $H dataset export "$OUT/$name-rendered" --format icvl --out "$OUT/$name-icvl"
  $H dataset import "$OUT/$name-icvl" --format icvl --out "$OUT/$name"
}

tracker() {  # tracker NAME RUN [FIT-OPTIONS...]: annotate fit --track from frame 0's true joints, no clicks after it; report
  local name=$1 run=$2
  shift 2
  [ -f "$OUT/$run/report/metrics.json" ] && return
  python3 - "$OUT/$name/frames.jsonl" "$OUT/$name.first-pose.jsonl" <<'PY'
import json, sys
first = json.loads(open(sys.argv[1]).readline())
open(sys.argv[2], "w").write(json.dumps({"frame": first["id"], "joints_m": first["joints"]["xyz_m"]}) + "\n")
PY
  /usr/bin/time -f "wall %e s, peak %M KB" $H annotate fit --data "$OUT/$name" --from-joints "$OUT/$name.first-pose.jsonl" \
    --track --threads "$THREADS" --out "$OUT/$run/ann.jsonl" "$@" 2>&1 | tr '\r' '\n' | grep -v '^annotate: ' \
    | tee "$OUT/$run.fit.txt"
  $H annotate report --data "$OUT/$name" --annotations "$OUT/$run/ann.jsonl" --out "$OUT/$run/report"
}

estimate() {  # estimate NAME MODEL: the model on every frame of the sequence, per-frame errors
  local json=$OUT/$1-$2.eval.json
  [ -f "$json" ] && return
  $H eval --model "$STR/$2.model" --data "$OUT/$1" --segment blob --json --per-frame --quiet --threads "$THREADS" \
    > "$json.partial"
  mv "$json.partial" "$json"
}

sequence B 5606 1000 1000
sequence C 5607 240 40
for s in B C; do
  tracker "$s" "$s-tracker"    # the annotator's defaults: a 32 x 15 swarm for the frames without clicks
  estimate "$s" str-ik           # STR
  estimate "$s" str-ik-refined   # the same trees + kinematic refinement
done
# FORTH's budget (64 particles x 25 generations, Oikonomidis et al. 2011): does a larger swarm come back after a jump?
tracker C C-tracker-64x25 --track-particles 64 --track-generations 25
/usr/bin/python3 scripts/str-sequence-plots.py "$OUT" "$OUT/plots" 40
