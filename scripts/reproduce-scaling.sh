#!/usr/bin/env bash
# Reproduces docs/reproduction/scaling.md: accuracy, training time and peak memory of the holistic,
# patch and LRF forests (thesis defaults) against the number of training frames, on the ICVL-like
# benchmark's 2K noisy test frames (docs/reproduction/lrf.md), and with in-plane augmentation at
# the largest size. Expects a release build (scripts/build.sh release).
#
# The generator's frame i depends on (seed, i) only, so the first N frames of the big corpus are
# the N-frame corpus (`train --frames N`); TRAIN20 (default: the big corpus) serves sizes up to
# its own frame count. Runs one training at a time, under nice, each wrapped in /usr/bin/time with
# the load average before and after (the machine may be shared).
#   SIZES="5000 20000 80000"  training frames (320000 needs a 320K corpus: COUNT=320000)
#   KINDS="holistic lrf patch"  (hsf too: HSO, evaluated at HSO_OPTIONS; lrf-refined: LRF with the
#                             options of docs/reproduction/lrf.md's "LRF refined")
#   AUGMENT="45 1"            in-plane augmentation at the largest size: degrees, copies ("" = none;
#                             holistic, lrf and patch only)
#   HSO_OPTIONS="--samples 10 --hypotheses 14 --bone-points 2 --finger-golden 0.1"
#                             the search of an hsf model's evaluation (docs/reproduction/hso.md's
#                             recommended operating point)
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HANDFORGE:-build/release/handforge}
OUT=${OUT:-out/scale}
SIZES=${SIZES:-5000 20000 80000}
KINDS=${KINDS:-holistic lrf patch}
AUGMENT=${AUGMENT-45 1}
COUNT=${COUNT:-80000}
read -r -a HSO_OPTIONS <<< "${HSO_OPTIONS:---samples 10 --hypotheses 14 --bone-points 2 --finger-golden 0.1}"
DATA=${DATA:-$OUT/icvl-$((COUNT / 1000))k}
TRAIN20=${TRAIN20:-$DATA}
TEST=${TEST:-out/forest/icvl-test}
mkdir -p "$OUT"
[ -f "$DATA/dataset.json" ] || nice -n 5 $H generate --config assets/configs/icvl-like.json --count "$COUNT" --out "$DATA" --quiet
[ -f "$TEST/dataset.json" ] || nice -n 5 $H generate --config assets/configs/icvl-like.json --count 2000 --seed 4242 --out "$TEST" --quiet

frames_in() { grep -c '' "$1/frames.jsonl"; }
corpus_for() { [ "$1" -le "$(frames_in "$TRAIN20")" ] && echo "$TRAIN20" || echo "$DATA"; }

kind_options() {  # kind_options KIND: train's --kind and the options KIND stands for
  case "$1" in
    lrf-refined) echo --kind lrf --refine-parts --all-frames-every-stage --features 500 --thresholds 20 ;;
    *) echo --kind "$1" ;;
  esac
}
train() {  # train NAME KIND FRAMES [OPTIONS...]: the model, its summary, time and load in NAME.train.txt
  local name=$1 kind=$2 n=$3
  shift 3
  [ -f "$OUT/$name.model" ] && return
  # shellcheck disable=SC2046
  { echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
    /usr/bin/time -f "wall %e s, peak %M KB" nice -n 5 $H train $(kind_options "$kind") --data "$(corpus_for "$n")" \
      --frames "$n" --depth noisy --threads 2 --out "$OUT/$name.model" "$@" 2>&1 | tr '\r' '\n' | grep -v '^read \|^train '
    echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"; } > "$OUT/$name.train.txt"
  cat "$OUT/$name.train.txt"
}
evaluate() {  # evaluate NAME KIND: noisy test frames, JSON metrics in NAME.json
  local search=()
  [ "$2" = hsf ] && search=("${HSO_OPTIONS[@]}")
  [ -f "$OUT/$1.json" ] || nice -n 5 $H eval --model "$OUT/$1.model" --data "$TEST" --depth noisy --json --quiet \
    "${search[@]}" > "$OUT/$1.json"
}

largest=0
for n in $SIZES; do
  [ "$n" -gt "$(frames_in "$DATA")" ] && { echo "skip $n frames: $DATA has $(frames_in "$DATA")"; continue; }
  largest=$n
  for k in $KINDS; do
    train "$k-$n" "$k" "$n"
    evaluate "$k-$n" "$k"
  done
done
if [ -n "$AUGMENT" ] && [ "$largest" -gt 0 ]; then
  read -r deg copies <<< "$AUGMENT"
  for k in $KINDS; do
    [ "$k" = hsf ] && continue
    train "$k-$largest-aug" "$k" "$largest" --augment-inplane "$deg" --augment-copies "$copies"
    evaluate "$k-$largest-aug" "$k"
  done
fi

runs() {  # runs KIND: --run options of its sizes
  for n in $SIZES; do [ -f "$OUT/$1-$n.json" ] && echo "--run $1-$((n / 1000))K=$OUT/$1-$n.json"; done
  [ -f "$OUT/$1-$largest-aug.json" ] && echo "--run $1-$((largest / 1000))K-augmented=$OUT/$1-$largest-aug.json"
  return 0
}
for k in $KINDS; do
  # shellcheck disable=SC2046
  $H compare --title "$k forest against training frames (2K noisy test frames)" --out "$OUT/$k" $(runs "$k")
done
