#!/usr/bin/env bash
# Reproduces models/gprnet.pt and the ablation tables of models/gprnet.md (the recipe shipped
# 2026-12-21, "A sixth measurement"): GPRNet and the paper's three ablations trained the same way,
# on 600 synthetic scenes of data seed 11 mixed with the apexes ParNet finds in 104 simulated
# surveys (30 % of the patches), 6430 steps of 16 patches, the Chamfer distance with L1, one core
# each, two side by side, for every training seed given (default: 1); then every network scored
# in one evaluation run per set: the geometric held-out scenes (40 of data seed 901, at 2 and
# 5 cm) and the dense held-out surveys (8 scenes of seeds 902-903 through ParNet, at 5 cm); and
# tools/ablation_seeds.py's tables.
#
# The data step simulates 30 survey sets of 4 scenes (lines 0.22-0.29 m apart, fast mode, 800
# MHz) and runs ParNet on them: about 4 s a scene and 3 s of ParNet with two threads on an idle
# machine (35 s a scene when first made, under a load not recorded); sets already made are kept,
# so an interrupted run resumes. It reproduces the shipped weights' sets exactly (seed 14's first
# scene: h5diff finds no difference in the B-scans, the ParNet sparse cloud is byte-identical).
# Training: 12-23 min a network at one thread, two side by side.
# usage: tools/train_gprnet.sh [WORK_DIR [SEED...]]
#   writes WORK_DIR/sv_S, det_svS (surveys and their ParNet sets),
#   VARIANT_sSEED.{pt,json,log}, eval_901{,_5cm}.json, eval_dense_5cm.json, seeds.md;
#   models/gprnet.pt is gprnet_s1.pt
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-/tmp/gprmap_gprnet}"
shift || true
SEEDS=("${@:-1}")
GPRMAP="$ROOT/build/gprmap"
mkdir -p "$WORK"
export OPENBLAS_NUM_THREADS=1

# Survey set S: 4 random scenes, 10 lines (even S) or 13 (odd S), through ParNet.
detected_set() {
  local s=$1 lines=$(($1 % 2 == 0 ? 10 : 13))
  if [[ ! -f "$WORK/det_sv$s/completion_set.json" ]]; then
    rm -rf "$WORK/sv_$s" "$WORK/det_sv$s"
    "$GPRMAP" dataset make --scenes 4 --seed "$s" --mode fast --lines "$lines" --objects 2:8 \
      --frequency-mhz 800 --threads 2 -o "$WORK/sv_$s" >"$WORK/sv_$s.log" 2>&1
    "$GPRMAP" dataset completion --from-surveys "$WORK/sv_$s" -o "$WORK/det_sv$s" --threads 2
  fi
}
TRAIN_SETS=({14..25} {28..41}) # seeds 26-27 are the choice set of models/gprnet.md
detected=()
for s in "${TRAIN_SETS[@]}"; do
  detected_set "$s"
  detected+=(--detected-data "$WORK/det_sv$s")
done
for s in 902 903; do detected_set "$s"; done

weights=()
for seed in "${SEEDS[@]}"; do
  for pair in "gprnet no_tnet" "no_seg no_concat"; do
    for v in $pair; do
      name="${v}_s${seed}"
      "$GPRMAP" train gprnet -o "$WORK/$name.pt" --variant "$v" --scenes 600 --data-seed 11 \
        --steps 6430 --batch 16 --lr 1e-3 --seed "$seed" --chamfer l1 --threads 1 \
        "${detected[@]}" --detected-share 0.3 --report "$WORK/$name.json" >"$WORK/$name.log" &
      weights+=(--weights "$name=$WORK/$name.pt")
    done
    wait
  done
done
[[ -f "$WORK/heldout_901/completion_set.json" ]] ||
  "$GPRMAP" dataset completion -o "$WORK/heldout_901" --examples 40 --seed 901
"$GPRMAP" eval complete --data "$WORK/heldout_901" "${weights[@]}" --threads 2 --json \
  >"$WORK/eval_901.json"
"$GPRMAP" eval complete --data "$WORK/heldout_901" "${weights[@]}" --threads 2 --threshold-m 0.05 \
  --json >"$WORK/eval_901_5cm.json"
# The two held-out survey sets scored as one.
"$GPRMAP" eval complete --data "$WORK/det_sv902" --data "$WORK/det_sv903" "${weights[@]}" \
  --threads 2 --threshold-m 0.05 --json >"$WORK/eval_dense_5cm.json"
"$ROOT/tools/ablation_seeds.py" "$WORK/eval_901.json" "$WORK/eval_901_5cm.json" \
  "$WORK/eval_dense_5cm.json" >"$WORK/seeds.md"
cat "$WORK/seeds.md"
