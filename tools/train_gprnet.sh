#!/usr/bin/env bash
# Reproduces models/gprnet.pt and the ablation table of models/gprnet.md: GPRNet and the paper's
# three ablations trained the same way (600 synthetic scenes of data seed 11, 4500 steps of 16
# patches, seed 1, the Chamfer loss with L1; the four run side by side, one core each), then every
# method scored on the held-out set (40 scenes of data seed 901) in one evaluation run. (The
# shipped gprnet.pt ran alone with --threads 2, whose sums run in another order: a rerun here is
# not bit-identical to it.)
# usage: tools/train_gprnet.sh [WORK_DIR]   (writes WORK_DIR/*.pt, *.json; copy gprnet.pt to models/)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-/tmp/gprmap_gprnet}"
GPRMAP="$ROOT/build/gprmap"
mkdir -p "$WORK"
export OPENBLAS_NUM_THREADS=1
for v in gprnet no_tnet no_seg no_concat; do
  "$GPRMAP" train gprnet -o "$WORK/$v.pt" --variant "$v" --scenes 600 --data-seed 11 --steps 4500 \
    --batch 16 --lr 1e-3 --seed 1 --chamfer l1 --threads 1 --report "$WORK/$v.json" >"$WORK/$v.log" &
done
wait
"$GPRMAP" dataset completion -o "$WORK/heldout_901" --examples 40 --seed 901
"$GPRMAP" eval complete --data "$WORK/heldout_901" --weights "gprnet=$WORK/gprnet.pt" \
  --weights "no_tnet=$WORK/no_tnet.pt" --weights "no_seg=$WORK/no_seg.pt" \
  --weights "no_concat=$WORK/no_concat.pt" --json >"$WORK/eval_901.json"
"$GPRMAP" eval complete --data "$WORK/heldout_901" --weights "gprnet=$WORK/gprnet.pt" \
  --weights "no_tnet=$WORK/no_tnet.pt" --weights "no_seg=$WORK/no_seg.pt" \
  --weights "no_concat=$WORK/no_concat.pt" --threshold-m 0.05 --json >"$WORK/eval_901_5cm.json"
