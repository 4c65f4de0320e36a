#!/usr/bin/env bash
# Reproduces models/apex_classifier.pt: the training and held-out data sets, the training run and
# the evaluation recorded in models/apex_classifier.md.
# usage: tools/train_apex_classifier.sh [WORK_DIR]   (default: /tmp/gprmap_apex)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
G="$ROOT/build/gprmap"
WORK="${1:-/tmp/gprmap_apex}"
mkdir -p "$WORK"
export OPENBLAS_NUM_THREADS=1

# Training data: 90 random 3 m scenes (soil drawn per scene from the six presets, 5 to 12 objects),
# 4 lines each way, 800 MHz, fast mode (about 10-15 min per 30 scenes on one thread).
for seed in 111 112 113; do
  "$G" dataset make --scenes 30 --seed "$seed" --mode fast --lines 4 --objects 5:12 \
    --frequency-mhz 800 --threads 1 -o "$WORK/train_$seed"
done
# Held out: ParNet's held-out set (other seeds, 12 scenes, all six soils among them).
"$G" dataset make --scenes 12 --seed 901 --mode fast --lines 4 --objects 3:10 --frequency-mhz 800 \
  --threads 1 -o "$WORK/heldout_800"

# The shipped weights: 6 augmented rounds of every line, 3000 steps of 64 patches, one thread
# (about 10 min), scored at the held-out set's labelled apexes and objects.
"$G" train apex-classifier --data "$WORK/train_111" --data "$WORK/train_112" \
  --data "$WORK/train_113" -o "$WORK/apex_classifier.pt" --rounds 6 --steps 3000 --batch 64 \
  --threads 1 --seed 1 --validate "$WORK/heldout_800" --report "$WORK/apex_classifier.json"
# The classes of ParNet's hits on the held-out set, with the velocities the detector estimates.
mkdir -p "$WORK/models"
cp "$ROOT/models/parnet.pt" "$WORK/apex_classifier.pt" "$WORK/models/"
GPRMAP_MODELS_DIR="$WORK/models" "$G" eval detect --data "$WORK/heldout_800" --json \
  >"$WORK/eval_heldout_800.json"
GPRMAP_MODELS_DIR="$WORK/models" "$G" eval detect --data "$WORK/heldout_800"
