#!/usr/bin/env bash
# Reproduces thesis Fig. 7.11 (HSO over the full sphere of global rotations, §7.7.2) on a corpus of
# the mshd-like config: the training frames' wrist rotations quantised into K clusters, one hsf per
# cluster and a rotation classifier (train --kind hsf --rotation-clusters K), evaluated conditioned
# on the true cluster (eval --true-rotation-cluster) and on the classifier's posterior, against one
# plain hsf (K = 1) on the same frames; mean error against time per frame over N.
# docs/reproduction/hso.md section 5 shows and discusses what it printed.
#   scripts/reproduce-hso-rotations.sh
# Environment (defaults in brackets):
#   HANDFORGE [build/release/handforge]  OUT [out/hso-rotations]  PLOTS [docs/reproduction/hso]
#   TRAIN_FRAMES [20000] (seed 2015, the config's)   TEST_FRAMES [1000] (seed 4242)
#   K [8]  rotation clusters (the thesis' 128 needs far more frames than one session trains)
#   M [10]  NS [1 2 4 8 16 32]  RANKING [--bone-points 2 --finger-golden 0.1]  (docs/reproduction/hso.md 4d)
#   SWEEP_FRAMES [0 = all test frames]
#   PYTHON [python3]  an interpreter with matplotlib (e.g. /usr/bin/python3 beside a pyenv shim)
# The config is assets/configs/mshd-like.json with right hands only (an hsf model learns one side).
# Results already in OUT are kept (remove OUT to redo). Timings go to OUT/*.txt with the load
# average before and after: run it on an idle machine, or say the load when quoting them.
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HANDFORGE:-build/release/handforge}
OUT=${OUT:-out/hso-rotations}
PLOTS=${PLOTS:-docs/reproduction/hso}
TRAIN_FRAMES=${TRAIN_FRAMES:-20000}
TEST_FRAMES=${TEST_FRAMES:-1000}
K=${K:-8}
M=${M:-10}
NS=${NS:-"1 2 4 8 16 32"}
read -r -a RANKING <<< "${RANKING---bone-points 2 --finger-golden 0.1}"
SWEEP_FRAMES=${SWEEP_FRAMES:-0}
mkdir -p "$OUT/sweep" "$PLOTS"
load() { echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"; }

# 1. The corpora: mshd-like (full sphere of views, ToF noise, forearm, background), right hands.
python3 - "$OUT/mshd-like-right.json" <<'PY'
import json, sys
c = json.load(open("assets/configs/mshd-like.json"))
c["sampling"]["shape"]["left_fraction"] = 0.0
json.dump(c, open(sys.argv[1], "w"), indent=2)
PY
"$H" generate --config "$OUT/mshd-like-right.json" --count "$TRAIN_FRAMES" --out "$OUT/train" --quiet
"$H" generate --config "$OUT/mshd-like-right.json" --count "$TEST_FRAMES" --seed 4242 --out "$OUT/test" --quiet

# 2. Training: K clusters' forests and the classifier, and the plain hsf, with the same options.
train() {  # CLUSTERS NAME
  if [ ! -f "$OUT/$2.model" ]; then
    { load; /usr/bin/time -f "wall %e s, user %U s, system %S s, peak %M KB" \
        "$H" train --kind hsf --rotation-clusters "$1" --data "$OUT/train" --depth noisy --threads 2 --out "$OUT/$2.model"; load; } \
      > "$OUT/train-$2.txt" 2>&1
  fi
  grep -v '/s, \(ETA\|elapsed\)' "$OUT/train-$2.txt" || true  # the summary, not the progress lines
}
train "$K" rotations
train 1 plain

# 3. Fig. 7.11: error against time per frame over N, one thread.
sweep() {  # VARIANT MODEL N [OPTIONS]
  local f="$OUT/sweep/$1-n$3.json"
  [ -s "$f" ] || "$H" eval --model "$OUT/$2.model" --data "$OUT/test" --depth noisy --json --quiet --threads 1 \
    --frames "$SWEEP_FRAMES" --samples "$M" --hypotheses "$3" "${RANKING[@]}" "${@:4}" > "$f"
}
{ load
  for n in $NS; do
    sweep truth rotations "$n" --true-rotation-cluster
    sweep classifier rotations "$n"
    sweep plain plain "$n"
  done
  load; } > "$OUT/sweep.txt"
cat "$OUT/sweep.txt"
"${PYTHON:-python3}" scripts/hso-rotation-plots.py "$OUT/sweep" "$PLOTS"
