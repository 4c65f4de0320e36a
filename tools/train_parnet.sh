#!/usr/bin/env bash
# Reproduces models/parnet.pt: the training and held-out data sets, the training run and the
# evaluation recorded in models/parnet.md. Takes about 2 h on 2 cores (75 min of data with one
# line at a time, less now that fast-mode lines run side by side; about 37 min of training on one
# core; a few minutes of evaluation).
# usage: tools/train_parnet.sh [WORK_DIR]   (default: /tmp/gprmap_parnet)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
G="$ROOT/build/gprmap"
WORK="${1:-/tmp/gprmap_parnet}"
mkdir -p "$WORK"

# Training data: 60 random 3 m scenes (soil drawn per scene from the six presets, 3 to 10 objects),
# 4 lines each way, 800 MHz, fast mode.
"$G" dataset make --scenes 60 --seed 101 --mode fast --lines 4 --objects 3:10 --frequency-mhz 800 \
  -o "$WORK/train_800"
# More training data at 1 GHz (20 scenes, 160 lines) and at 400 MHz (40 scenes, 320 lines).
"$G" dataset make --scenes 20 --seed 103 --mode fast --lines 4 --objects 3:10 --frequency-mhz 1000 \
  -o "$WORK/train_1000"
"$G" dataset make --scenes 40 --seed 104 --mode fast --lines 4 --objects 3:10 --frequency-mhz 400 \
  -o "$WORK/train_400"
# Held out (other seeds): 12 scenes at 800 MHz and 24 at 400 MHz; together all six soils.
"$G" dataset make --scenes 12 --seed 901 --mode fast --lines 4 --objects 3:10 --frequency-mhz 800 \
  -o "$WORK/heldout_800"
"$G" dataset make --scenes 24 --seed 102 --mode fast --lines 4 --objects 3:10 --frequency-mhz 400 \
  -o "$WORK/heldout_400"

# The shipped weights, in two stages (targets: the labels' near-apex parts): 15 epochs of 400 steps
# on the 800 MHz and 1 GHz sets, then 6 epochs of 400 steps at half the rate with the 400 MHz set.
OPENBLAS_NUM_THREADS=1 "$G" train parnet --data "$WORK/train_800" --data "$WORK/train_1000" \
  -o "$WORK/parnet_stage1.pt" --epochs 15 --steps-per-epoch 400 --batch 16 --lr 2e-3 --seed 1 \
  --threads 1 --label-moveout-periods 3 --report "$WORK/parnet_stage1.json"
OPENBLAS_NUM_THREADS=1 "$G" train parnet --data "$WORK/train_800" --data "$WORK/train_1000" \
  --data "$WORK/train_400" --init "$WORK/parnet_stage1.pt" -o "$WORK/parnet.pt" --epochs 6 \
  --steps-per-epoch 400 --batch 16 --lr 1e-3 --seed 2 --threads 1 --label-moveout-periods 3 \
  --report "$WORK/parnet_training.json"

for set in heldout_800 heldout_400; do
  "$G" eval detect --data "$WORK/$set" --weights "$WORK/parnet.pt" --json >"$WORK/eval_$set.json"
  "$G" eval detect --data "$WORK/$set" --weights "$WORK/parnet.pt"
  "$G" eval detect --data "$WORK/$set" --weights "$WORK/parnet.pt" --min-label-contrast 3
done
echo "weights: $WORK/parnet.pt (copy to $ROOT/models/parnet.pt to ship them)"
