#!/usr/bin/env bash
# The STR forest (thesis Ch. 5) on a domain-shifted stand-in, written up in
# docs/reproduction/str.md. Expects a release build (scripts/build.sh release). Everything goes to
# $OUT (default out/str). What the stand-in is, and what it is not yet:
#   S (synthetic)  generated ICVL-camera frames of the default mesh, clean depth, no forearm or
#                  background: what a renderer gives;
#   R (real)       generated with other seeds and another hand mesh, the LibHand rig
#                  (assets/third_party/libhand/hand_right.dae: its own proportions, so one shape; with
#                  R_MESH=default the default mesh with every hand shape varied, the stand-in before
#                  the rig), the structured-light sensor model (dropout, shadows, quantisation; its
#                  working range starts at 0.4 m, so both sides place the hand at 0.45-0.75 m), a
#                  forearm in every frame and a background plane in most, then exported to the ICVL
#                  layout and imported back as a real capture is (depth and joints only: no labels,
#                  pose or shape); the joints (the rig's own) are used for the simulated clicks and
#                  for scoring, never for training;
#   labels         simulated clicks (2 px noise) on every K-th R frame -> annotate fit -> pair (fits
#                  and synthetic twins are the default mesh, as with a real capture).
# The page's run is the defaults: ICVL's camera and layout, no clutter. LAYOUT=nyu makes both sides
# NYU's camera (640 x 480) and imports R through the NYU layout (depth_1_*.png + joint_data.mat);
# CLUTTER=P puts boxes, spheres and cylinders around R's hand in a fraction P of its frames
# (sampling.clutter, docs/formats.md). GOAL_ONLY=1 makes only the goal's models (patch-synthetic,
# str-ik, str-ik-refined; no clicked pairs): what the thesis-scale run of the page used.
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HANDFORGE:-build/release/handforge}
OUT=${OUT:-out/str}
S_FRAMES=${S_FRAMES:-10000}
R_FRAMES=${R_FRAMES:-2000}
TEST_FRAMES=${TEST_FRAMES:-200}
EVERY=${EVERY:-5}   # label every 5th real frame: 20 %
THREADS=${THREADS:-2}
SAMPLES=${SAMPLES:-0}   # patches per tree, a reservoir sample of all (train --samples, §5.4.2.1); 0 = all
REAL_WEIGHT=${REAL_WEIGHT:-10}   # --real-weight of the STR forests, chosen on real-val (WEIGHTS below)
WEIGHTS=${WEIGHTS:-1 3 5 25}     # the other weights tried on real-val ("" skips the sweep)
R_MESH=${R_MESH:-libhand}   # libhand | default: the hand of the real frames R
LAYOUT=${LAYOUT:-icvl}      # icvl | nyu: the camera of both sides, and the layout R is imported through
CLUTTER=${CLUTTER:-0}       # fraction of R's frames with clutter objects around the hand
GOAL_ONLY=${GOAL_ONLY:-0}   # 1: only the goal's three models
case "$LAYOUT" in
  icvl) distance='[0.45, 0.75]' ;;
  nyu)  distance='[0.55, 0.85]' ;;  # NYU's sensor range starts at 0.5 m
  *) echo "reproduce-str.sh: LAYOUT='$LAYOUT', expected icvl or nyu" >&2; exit 2 ;;
esac
clutter=''
[ "$CLUTTER" = 0 ] || clutter=', "clutter": {"probability": '"$CLUTTER"'}'
case "$R_MESH" in
  libhand) real_model='"model": "assets/third_party/libhand/hand_right.dae", '
           real_shape='"shape": {"vary": false, "left_fraction": 0.0}' ;;
  default) real_model=''
           real_shape='"shape": {"vary": true, "left_fraction": 0.0}' ;;
  *) echo "reproduce-str.sh: R_MESH='$R_MESH', expected libhand or default" >&2; exit 2 ;;
esac
mkdir -p "$OUT"

config() {  # config FILE SEED REAL: the stand-in's generator config
  local real=$3
  if [ "$real" = 1 ]; then
    extra="$real_model"'"noise": "structured-light", "sampling": {"pose": {"sampler": "bending"}, '
    extra+='"view": {"mode": "grid", "roll_deg": [-30, 30], "pitch_deg": [-45, 45], "yaw_deg": [-60, 60], "inplane_deg": [-45, 45]}, '
    extra+='"placement": {"distance_m": '"$distance"'}, '"$real_shape"', '
    extra+='"forearm": {"probability": 1.0}, "background": {"probability": 0.7, "gap_m": [0.1, 0.6]}'"$clutter"'}'
  else
    extra='"noise": "none", "sampling": {"pose": {"sampler": "bending"}, '
    extra+='"view": {"mode": "grid", "roll_deg": [-30, 30], "pitch_deg": [-45, 45], "yaw_deg": [-60, 60], "inplane_deg": [-45, 45]}, '
    extra+='"placement": {"distance_m": '"$distance"'}, "shape": {"left_fraction": 0.0}, '
    extra+='"forearm": {"probability": 0.0}, "background": {"probability": 0.0}}'
  fi
  echo "{\"seed\": $2, \"camera\": {\"preset\": \"$LAYOUT\"}, \"output\": {\"format\": \"native\"}, $extra}" > "$1"
}

real_capture() {  # real_capture NAME SEED COUNT: rendered, exported to the LAYOUT, imported back
  local name=$1
  [ -f "$OUT/$name/dataset.json" ] && return
  config "$OUT/$name.json" "$2" 1
  $H generate --config "$OUT/$name.json" --count "$3" --threads "$THREADS" --out "$OUT/$name-rendered" --quiet
  $H dataset export "$OUT/$name-rendered" --format "$LAYOUT" --out "$OUT/$name-$LAYOUT"
  $H dataset import "$OUT/$name-$LAYOUT" --format "$LAYOUT" --out "$OUT/$name"
}

[ -f "$OUT/posedb.hfdb" ] || $H posedb build --count 65536 --quiet --out "$OUT/posedb.hfdb"
if [ ! -f "$OUT/synthetic/dataset.json" ]; then
  config "$OUT/synthetic.json" 2014 0
  $H generate --config "$OUT/synthetic.json" --count "$S_FRAMES" --threads "$THREADS" --out "$OUT/synthetic" --quiet
fi
real_capture real 7 "$R_FRAMES"
real_capture real-test 4242 "$TEST_FRAMES"
real_capture real-val 777 "$TEST_FRAMES"   # a validation set: --real-weight is chosen on it, never on real-test

# A person's labels on every EVERY-th real frame: simulated clicks -> annotate fit -> pair. And the
# same frames fitted by IK to their true joints (annotate fit --from-joints): an annotator whose
# clicks are exact and whose fits do not fail, to see what STR does with good pairs.
if [ "$GOAL_ONLY" != 1 ] && [ ! -f "$OUT/pairs-clicks/pairs.jsonl" ]; then
  $H annotate simulate-clicks --data "$OUT/real" --every "$EVERY" --out "$OUT/clicks.jsonl"
  $H annotate fit --data "$OUT/real" --clicks "$OUT/clicks.jsonl" --posedb "$OUT/posedb.hfdb" --out "$OUT/ann-clicks.jsonl" \
    --threads "$THREADS" --quiet
  $H pair --data "$OUT/real" --annotations "$OUT/ann-clicks.jsonl" --out "$OUT/pairs-clicks" --include-flagged --quiet
fi
ik_pairs() {  # ik_pairs EVERY NAME: every EVERY-th real frame fitted by IK to its true joints, paired
  local every=$1 name=$2
  [ -f "$OUT/$name/pairs.jsonl" ] && return
  python3 - "$OUT" "$every" "$name" <<'PY'
import json, sys
out, every, name = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with open(f"{out}/{name}.joints.jsonl", "w") as o:
    for i, line in enumerate(open(f"{out}/real/frames.jsonl")):
        if i % every == 0:
            r = json.loads(line)
            o.write(json.dumps({"frame": r["id"], "joints_m": r["joints"]["xyz_m"]}) + "\n")
PY
  $H annotate fit --data "$OUT/real" --from-joints "$OUT/$name.joints.jsonl" --out "$OUT/ann-$name.jsonl" --threads "$THREADS" --quiet
  $H pair --data "$OUT/real" --annotations "$OUT/ann-$name.jsonl" --out "$OUT/$name" --include-flagged --quiet
}
[ -f "$OUT/pairs-ik/pairs.jsonl" ] || ik_pairs "$EVERY" pairs-ik

evaluate() {  # evaluate NAME: joint errors on the test frames, and the speed
  [ -f "$OUT/$1.eval.json" ] || $H eval --model "$OUT/$1.model" --data "$OUT/real-test" --segment blob --json --quiet \
    > "$OUT/$1.eval.json"
  [ -f "$OUT/$1.bench.txt" ] || $H bench estimate --model "$OUT/$1.model" --data "$OUT/real-test" --segment blob \
    --frames 200 --seconds 5 --threads 1 > "$OUT/$1.bench.txt"
}
model() {  # model NAME TRAIN-OPTIONS...: trained (output, wall time and peak memory in NAME.train.txt), evaluated
  local name=$1
  shift
  [ -f "$OUT/$name.model" ] || { /usr/bin/time -f "wall %e s, peak %M KB" $H train "$@" --samples "$SAMPLES" --out "$OUT/$name.model" \
    --threads "$THREADS" 2>&1 | tr '\r' '\n' | grep -v '^read \|^train ' | tee "$OUT/$name.train.txt"; }
  evaluate "$name"
}
validate() {  # validate NAME: joint errors on real-val
  [ -f "$OUT/$1.val.json" ] || $H eval --model "$OUT/$1.model" --data "$OUT/real-val" --segment blob --json --quiet \
    > "$OUT/$1.val.json"
}
compare() {  # compare NAME...: one table and the fraction-within curves of the runs that exist, in $OUT/compare
  local runs=()
  for m in "$@"; do [ -f "$OUT/$m.eval.json" ] && runs+=(--run "$m=$OUT/$m.eval.json"); done
  $H compare --title "STR stand-in: real test frames, blob segmentation" --out "$OUT/compare" "${runs[@]}"
}
refined() {  # refined NAME MODEL POSEDB: MODEL's trees with the kinematic refinement fitted to POSEDB, evaluated
  [ -f "$OUT/$1.model" ] || $H model refine "$OUT/$2.model" --posedb "$3" --out "$OUT/$1.model"
  evaluate "$1"
}
parts() {  # parts NAME: Fig. 5.5's per-part accuracy, on the test frames as rendered (their label maps), blob-segmented
  [ -f "$OUT/$1.parts.json" ] || $H eval --model "$OUT/$1.model" --data "$OUT/real-test-rendered" --segment blob --json --quiet \
    > "$OUT/$1.parts.json"
}
# The same forest (3 trees, depth 20, 100 x 10 candidates, 100 pixels per frame), most telling first.
# STR's leaves weight their votes by their labelled share (--labelled-share-votes, docs/reproduction/str.md):
# with the thesis' votes alone a leaf of mostly unlabelled real patches votes as surely as a labelled one.
# Each labelled real patch weighs REAL_WEIGHT synthetic ones (--real-weight, docs/reproduction/str.md).
STR_ANY_WEIGHT=(--kind str --synthetic "$OUT/synthetic" --real "$OUT/real" --labelled-share-votes)
STR=("${STR_ANY_WEIGHT[@]}" --real-weight "$REAL_WEIGHT")
model patch-synthetic --kind patch --data "$OUT/synthetic"
model str-ik "${STR[@]}" --pairs "$OUT/pairs-ik"
refined str-ik-refined str-ik "$OUT/posedb.hfdb"
if [ "$GOAL_ONLY" = 1 ]; then
  for m in patch-synthetic str-ik str-ik-refined; do validate "$m"; done
  compare patch-synthetic str-ik-refined str-ik
  exit 0
fi
model str-clicks "${STR[@]}" --pairs "$OUT/pairs-clicks"
refined str-clicks-refined str-clicks "$OUT/posedb.hfdb"
model str-ik-transductive-only "${STR[@]}" --pairs "$OUT/pairs-ik" --no-unsupervised

# How much each real-data ingredient buys: 0, 5, 20 (above) and 50 % of the real frames labelled.
model str-none "${STR[@]}"
refined str-none-refined str-none "$OUT/posedb.hfdb"
for pc in 5 50; do
  ik_pairs $((100 / pc)) "pairs-ik-${pc}pc"
  model "str-ik-${pc}pc" "${STR[@]}" --pairs "$OUT/pairs-ik-${pc}pc"
  refined "str-ik-${pc}pc-refined" "str-ik-${pc}pc" "$OUT/posedb.hfdb"
done

# Fig. 5.5: part classification of the baseline on real only (the labelled real frames, PAIRS/real),
# synthetic only, real + synthetic (the patch trainer reads one dataset: an STR forest that learns
# Q_p at every node, --t-alpha 0 --t-beta 1 --tss-probability 0, from S and the pairs, with the
# thesis' votes, is the patch forest on both), STR with Q_u = 1, and STR.
model patch-real --kind patch --data "$OUT/pairs-ik/real"
model patch-real-synthetic --kind str --synthetic "$OUT/synthetic" --real "$OUT/real" --pairs "$OUT/pairs-ik" \
  --t-alpha 0 --t-beta 1 --tss-probability 0 --no-unsupervised
for m in patch-real patch-synthetic patch-real-synthetic str-ik-transductive-only str-ik; do parts "$m"; done

# The weight of a labelled real patch, chosen on the validation set; each also scored on the test set.
validate patch-synthetic
validate str-ik-refined
for w in $WEIGHTS; do
  model "str-ik-w$w" "${STR_ANY_WEIGHT[@]}" --real-weight "$w" --pairs "$OUT/pairs-ik"
  refined "str-ik-refined-w$w" "str-ik-w$w" "$OUT/posedb.hfdb"
  validate "str-ik-refined-w$w"
done

compare patch-synthetic str-ik-refined str-ik str-clicks-refined str-ik-transductive-only str-none-refined \
  str-ik-5pc-refined str-ik-50pc-refined patch-real patch-real-synthetic
