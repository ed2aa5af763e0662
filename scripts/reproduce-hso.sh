#!/usr/bin/env bash
# Reproduces thesis Ch. 7 (hierarchical sampling forests and HSO) on the ICVL-like benchmark of
# docs/reproduction/lrf.md: the 12 node forests trained on its 20K frames, HSO evaluated on its
# 2K test frames (noisy depth, ground-truth segmentation), the search sweeps of Fig. 7.8, the
# comparison of Fig. 7.9 and the speed of docs/PERFORMANCE.md. docs/reproduction/hso.md shows
# and discusses what it printed.
#   scripts/reproduce-hso.sh
# Environment (defaults in brackets):
#   HANDFORGE [build/release/handforge]  TRAIN [out/forest/icvl-train]  TEST [out/forest/icvl-test]
#   OUT [out/hso]   PLOTS [docs/reproduction/hso]
#   M N [10 26]                   the operating point docs/reproduction/hso.md recommends, with
#   ACCURATE_N [128]              the N of Fig. 7.9's most accurate HSO run (section 4f), besides N
#   RANKING [--bone-points 2 --finger-golden 0.1]  its per-node ranking options (empty = the thesis' silver energy);
#   BLEND [0.08]                  its --blend (0 = the thesis' best hypothesis; section 4h)
#                                 the Fig. 7.8 sweeps always rank and choose as the thesis does
#   SWEEP_FRAMES [100]            test frames of the Fig. 7.8 sweeps (N up to 1000 costs ~1 s a frame)
#   M1_NS [100 200 ... 1000]      N of the M = 1 line of Fig. 7.8a;  M30_NS [5 10 15 20] of M = 30
#   GRID_MS [1 3 6 15 30]  GRID_NS [1 5 10 20 40]   Fig. 7.8b
#   BASELINES [out/lrf]           folder with the LRF page's eval JSONs (lrf-geodesic.json, holistic.json,
#                                 patch.json, lrf-refined.json); the ones present join Fig. 7.9
#   SEQUENCES [10]  SEQUENCE_FRAMES [100]  the temporal term's sequences (section 6; seed 4343)
# Results already in OUT are kept (remove OUT to redo). Timings go to OUT/*.txt with the load
# average before and after: run it on an idle machine, or say the load when quoting them.
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HANDFORGE:-build/release/handforge}
TRAIN=${TRAIN:-out/forest/icvl-train}
TEST=${TEST:-out/forest/icvl-test}
OUT=${OUT:-out/hso}
PLOTS=${PLOTS:-docs/reproduction/hso}
M=${M:-10}
N=${N:-26}
ACCURATE_N=${ACCURATE_N:-128}
SEQUENCES=${SEQUENCES:-10}
SEQUENCE_FRAMES=${SEQUENCE_FRAMES:-100}
read -r -a RANKING <<< "${RANKING---bone-points 2 --finger-golden 0.1}"
BLEND=${BLEND:-0.08}
SWEEP_FRAMES=${SWEEP_FRAMES:-100}
M1_NS=${M1_NS:-"100 200 300 400 500 600 700 800 900 1000"}
M30_NS=${M30_NS:-"5 10 15 20"}
GRID_MS=${GRID_MS:-"1 3 6 15 30"}
GRID_NS=${GRID_NS:-"1 5 10 20 40"}
BASELINES=${BASELINES:-out/lrf}
/usr/bin/python3 -c "import matplotlib" 2>/dev/null ||
  { echo "reproduce-hso.sh: the Fig. 7.8 plots need matplotlib for /usr/bin/python3: apt-get install python3-matplotlib" >&2; exit 1; }
mkdir -p "$OUT/sweep" "$PLOTS"
load() { echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"; }

# 1. Training: the 12 forests, wall time and peak memory (goal: 15 minutes on two cores).
if [ ! -f "$OUT/hsf.model" ]; then
  { load; /usr/bin/time -f "wall %e s, user %U s, system %S s, peak %M KB" \
      "$H" train --kind hsf --data "$TRAIN" --depth noisy --threads 2 --quiet --out "$OUT/hsf.model"; load; } \
    > "$OUT/train.txt" 2>&1
fi
cat "$OUT/train.txt"

# 2. Accuracy at the operating point, and without the golden energy (N = 1), by layer.
evaluate() {  # N FILE [BLEND]: the whole test corpus at M, N (kept: remove OUT to redo)
  [ -s "$2" ] || "$H" eval --model "$OUT/hsf.model" --data "$TEST" --depth noisy --json --quiet --samples "$M" --hypotheses "$1" \
    "${RANKING[@]}" --blend "${3:-$BLEND}" > "$2"
}
evaluate "$N" "$OUT/hsf.json"
evaluate 1 "$OUT/hsf-n1.json"
evaluate "$ACCURATE_N" "$OUT/hsf-n$ACCURATE_N.json"
evaluate "$N" "$OUT/hsf-best.json" 0
python3 scripts/hso-layer-errors.py "HSO M = $M, N = $N=$OUT/hsf.json" "HSO M = $M, N = 1=$OUT/hsf-n1.json"

# 3. Fig. 7.8: error against time (M = 1 and M = 30) and over the M x N grid, one thread.
sweep() {
  local f="$OUT/sweep/m$1-n$2.json"
  [ -s "$f" ] || "$H" eval --model "$OUT/hsf.model" --data "$TEST" --depth noisy --json --quiet --threads 1 \
    --frames "$SWEEP_FRAMES" --samples "$1" --hypotheses "$2" > "$f"
}
load > "$OUT/sweep-load.txt"
for n in $M1_NS; do sweep 1 "$n"; done
for n in $M30_NS; do sweep 30 "$n"; done
for m in $GRID_MS; do for n in $GRID_NS; do sweep "$m" "$n"; done; done
load >> "$OUT/sweep-load.txt"
cat "$OUT/sweep-load.txt"
/usr/bin/python3 scripts/hso-sweep-plots.py "$OUT/sweep" "$PLOTS"

# 4. Fig. 7.9: HSO against the LRF page's methods on the fraction-within curves (eq. 4.3, 4.5).
runs=(--run "HSO, N $N=$OUT/hsf.json" --run "HSO, N $ACCURATE_N=$OUT/hsf-n$ACCURATE_N.json"
      --run "HSO, N $N, best hypothesis=$OUT/hsf-best.json")
for b in lrf-geodesic:LRF lrf-refined:"LRF refined" holistic:holistic patch:patch; do
  [ -f "$BASELINES/${b%%:*}.json" ] && runs+=(--run "${b#*:}=$BASELINES/${b%%:*}.json")
done
"$H" compare --title "HSO against LRF and the baselines (Fig. 7.9)" --out "$OUT/methods" "${runs[@]}"
cp "$OUT/methods/fraction_within.png" "$PLOTS/methods_fraction_within.png"
cp "$OUT/methods/joint_errors.png" "$PLOTS/methods_joint_errors.png"

# 5. Speed at the operating point, depth to 21 joints (goals: 100 frames/s on one core, 200 on two).
{ load
  "$H" bench estimate --model "$OUT/hsf.model" --data "$TEST" --threads 1 --seconds 5 --samples "$M" --hypotheses "$N" "${RANKING[@]}" --blend "$BLEND"
  "$H" bench estimate --model "$OUT/hsf.model" --data "$TEST" --threads 2 --seconds 5 --samples "$M" --hypotheses "$N" "${RANKING[@]}" --blend "$BLEND"
  load; } > "$OUT/speed.txt" 2>&1
cat "$OUT/speed.txt"

# 6. The temporal term (§7.6.1): sequences of the benchmark's config (farther away, so that the
# hand stays in the image at any pose), HSO at the operating point with and without --temporal.
python3 - "$OUT/icvl-like-sequences.json" "$SEQUENCE_FRAMES" <<'PY'
import json, sys
c = json.load(open("assets/configs/icvl-like.json"))
c["sampling"]["placement"]["distance_m"] = [0.3, 0.6]
c["sampling"]["sequence"] = {"enabled": True, "frames": int(sys.argv[2])}
json.dump(c, open(sys.argv[1], "w"), indent=2)
PY
"$H" generate --config "$OUT/icvl-like-sequences.json" --count $((SEQUENCES * SEQUENCE_FRAMES)) --seed 4343 \
  --out "$OUT/sequences" --threads 2 --quiet
for temporal in "" --temporal; do
  f="$OUT/sequences-n$N$temporal.json"
  [ -s "$f" ] || "$H" eval --model "$OUT/hsf.model" --data "$OUT/sequences" --depth noisy --json --quiet \
    --samples "$M" --hypotheses "$N" "${RANKING[@]}" --blend "$BLEND" ${temporal:+"$temporal"} > "$f"
  echo "$f: $(python3 -c "import json, sys; print(round(json.load(open(sys.argv[1]))['mean_error_mm'], 2), 'mm')" "$f")"
done
