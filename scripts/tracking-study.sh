#!/usr/bin/env bash
# The tracking studies of docs/annotator.md ("Tracking on held-out sequences"): study B's config
# (ICVL camera, structured light, forearm and background in every frame) generated with the given
# seeds and lengths, clicks simulated on every 10th frame, `annotate fit --track` on two threads and
# `annotate report` against the dataset's joints. Prints one line per sequence: wall time, frames/s,
# the fit's CPU time (user + system: on a loaded machine the figure to compare), mean error, frames
# above 15 mm and flag recall.
#   scripts/tracking-study.sh HANDFORGE OUT SEED:FRAMES...
#   e.g. scripts/tracking-study.sh build/release/handforge out/track 7:300 31:60 32:60 34:60
# Inputs already in OUT (sequences, the 65,536-pose database, clicks) are reused; a run's outputs
# go to OUT/TAG-SEED-FRAMES where TAG is $TAG (default "run"), so two binaries can be compared;
# $FIT_OPTIONS is passed to `annotate fit` (e.g. "--track-generations 10"), so two settings can.
# generate refuses a seed whose random hand cannot stay in the image at 0.5 m (33 and 40 do): take
# another.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: scripts/tracking-study.sh HANDFORGE OUT SEED:FRAMES..." >&2
  exit 2
fi
H=$(realpath "$1")
out=$2
shift 2
tag=${TAG:-run}
read -r -a fit_options <<< "${FIT_OPTIONS:-}"
mkdir -p "$out"
cd "$out"
[ -f posedb65k.hfdb ] || "$H" posedb build --count 65536 --seed 1 --out posedb65k.hfdb --quiet
for spec in "$@"; do
  seed=${spec%%:*} frames=${spec##*:}
  if ! [[ $seed =~ ^[0-9]+$ && $frames =~ ^[0-9]+$ ]]; then
    echo "tracking-study.sh: '$spec': expected SEED:FRAMES, two integers" >&2
    exit 2
  fi
  seq=seq$seed-$frames
  if [ ! -f "$seq/dataset.json" ]; then
    cat > "$seq.json" <<JSON
{"count": $frames, "seed": $seed, "camera": "icvl", "noise": "structured-light",
 "sampling": {"pose": {"sampler": "bending"},
              "view": {"mode": "grid", "pitch_deg": [-40, 40], "yaw_deg": [-60, 60]},
              "placement": {"distance_m": [0.35, 0.5]},
              "shape": {"vary": true, "left_fraction": 0},
              "forearm": {"probability": 1},
              "background": {"probability": 1, "gap_m": [0.1, 0.4]},
              "sequence": {"enabled": true, "frames": $frames}}}
JSON
    "$H" generate --config "$seq.json" --out "$seq" --quiet
    "$H" annotate simulate-clicks --data "$seq" --noise-px 2 --every 10 --out "$seq.clicks.jsonl" > /dev/null
  fi
  run=$tag-$seed-$frames
  rm -rf "$run"
  start=$(date +%s.%N)
  /usr/bin/time -f '%U %S' -o "$run.time" \
    "$H" annotate fit --data "$seq" --clicks "$seq.clicks.jsonl" --posedb posedb65k.hfdb --out "$run/ann.jsonl" \
    --track --threads 2 "${fit_options[@]}" > "$run.log" 2>&1
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  cpu=$(awk '{print $1 + $2}' "$run.time")
  report=$("$H" annotate report --data "$seq" --annotations "$run/ann.jsonl" --out "$run/report" | head -n 1)
  printf '%s seed %s, %s frames: %.1f s, %.2f frames/s, CPU %.1f s, load %s; %s\n' "$tag" "$seed" "$frames" "$wall" \
    "$(echo "$frames / $wall" | bc -l)" "$cpu" "$(cut -d' ' -f1 /proc/loadavg)" "${report#*: }"
done
