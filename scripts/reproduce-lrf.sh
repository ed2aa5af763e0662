#!/usr/bin/env bash
# Reproduces docs/reproduction/lrf.md: LRF (thesis Ch. 6) against the holistic and patch baselines
# on a generated ICVL-like benchmark, the topology study (Fig. 6.10), the error regressor
# (Fig. 6.11) and error against the number of trees (Fig. 6.12). Expects a release build
# (scripts/build.sh release). Corpora and baseline models are made first when missing (the
# commands of docs/estimators.md). Everything goes to $OUT (default out/lrf).
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HANDFORGE:-build/release/handforge}
F=${FOREST_OUT:-out/forest}
OUT=${OUT:-out/lrf}
mkdir -p "$F" "$OUT"
[ -f "$F/icvl-train/dataset.json" ] || $H generate --config assets/configs/icvl-like.json --count 20000 --out "$F/icvl-train" --quiet
[ -f "$F/icvl-test/dataset.json" ] || $H generate --config assets/configs/icvl-like.json --count 2000 --seed 4242 --out "$F/icvl-test" --quiet
[ -f "$F/icvl-holistic.model" ] || $H train --kind holistic --data "$F/icvl-train" --depth noisy --out "$F/icvl-holistic.model"
[ -f "$F/icvl-patch.model" ] || $H train --kind patch --data "$F/icvl-train" --depth noisy --out "$F/icvl-patch.model"

train() {  # train NAME OPTIONS...: one LRF on the 20K noisy frames, its output kept in NAME.train.txt
  local name=$1
  shift
  [ -f "$OUT/$name.model" ] || { /usr/bin/time -f "wall %e s, peak %M KB" $H train --kind lrf --data "$F/icvl-train" \
    --depth noisy --out "$OUT/$name.model" "$@" 2>&1 | tr '\r' '\n' | grep -v '^read \|^train lrf:' | tee "$OUT/$name.train.txt"; }
}
evaluate() {  # evaluate NAME MODEL [OPTIONS...]: noisy test frames, JSON metrics in NAME.json
  local name=$1 model=$2
  shift 2
  [ -f "$OUT/$name.json" ] || $H eval --model "$model" --data "$F/icvl-test" --depth noisy --json --quiet "$@" > "$OUT/$name.json"
}

train lrf-geodesic
train lrf-euclidean --topology euclidean
# The distances of eq. 6.2 at the regressed joints instead of the bones' centres (Fig. 6.7b).
train lrf-geodesic-at-joints --topology-points parts
for s in 1 2 3 4 5; do train "lrf-random$s" --topology random --topology-seed "$s"; done
train lrf-no-error-regressor --no-error-regressor
train lrf-canonical21 --parts canonical21
# Not the thesis' method: every stage on all frames, a refinement stage per part, 500 x 20 candidates.
train lrf-refined --refine-parts --all-frames-every-stage --features 500 --thresholds 20

for m in geodesic geodesic-at-joints euclidean random1 random2 random3 random4 random5 no-error-regressor canonical21 refined; do
  evaluate "lrf-$m" "$OUT/lrf-$m.model"
done
evaluate holistic "$F/icvl-holistic.model"
evaluate patch "$F/icvl-patch.model"
for t in 1 2 4 8 12 16; do evaluate "lrf-geodesic-trees$t" "$OUT/lrf-geodesic.model" --trees "$t"; done
[ -d "$OUT/report-lrf" ] || $H eval --model "$OUT/lrf-geodesic.model" --data "$F/icvl-test" --depth noisy --report "$OUT/report-lrf" --quiet

$H compare --title "LRF against the baselines (20K training, 2K noisy test frames)" --out "$OUT/methods" \
  --run "LRF=$OUT/lrf-geodesic.json" --run "LRF refined=$OUT/lrf-refined.json" --run "holistic=$OUT/holistic.json" \
  --run "patch=$OUT/patch.json"
$H compare --title "Topologies (Fig. 6.10)" --out "$OUT/topologies" --run "geodesic=$OUT/lrf-geodesic.json" \
  --run "euclidean=$OUT/lrf-euclidean.json" $(for s in 1 2 3 4 5; do echo "--run random$s=$OUT/lrf-random$s.json"; done)
$H compare --title "Cascaded error regressor (Fig. 6.11)" --out "$OUT/error_regressor" \
  --run "with error regressor=$OUT/lrf-geodesic.json" --run "without=$OUT/lrf-no-error-regressor.json"
$H compare --title "Number of trees (Fig. 6.12)" --out "$OUT/trees" \
  $(for t in 1 2 4 8 12 16; do echo "--run $t-trees=$OUT/lrf-geodesic-trees$t.json"; done)
$H compare --title "Where the LTM's distances are measured (Fig. 6.7b)" --out "$OUT/topology_points" \
  --run "bone centres (phalanges)=$OUT/lrf-geodesic.json" --run "joints (parts)=$OUT/lrf-geodesic-at-joints.json"
$H compare --title "Parts searched for" --out "$OUT/parts" \
  --run "thesis16=$OUT/lrf-geodesic.json" --run "canonical21=$OUT/lrf-canonical21.json"
[ -n "${SKIP_BENCH:-}" ] || for m in lrf-geodesic.model lrf-refined.model "$F/icvl-holistic.model" "$F/icvl-patch.model"; do
  model=$m; [ -f "$model" ] || model="$OUT/$m"
  $H bench estimate --model "$model" --data "$F/icvl-test" --threads 1 --seconds 3
done
