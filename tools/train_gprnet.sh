#!/usr/bin/env bash
# Reproduces models/gprnet.pt and the ablation tables of models/gprnet.md: GPRNet and the paper's
# three ablations trained the same way (600 synthetic scenes of data seed 11, 4500 steps of 16
# patches, the Chamfer loss with L1; one core each, two side by side), for every training seed
# given (default: 1), then every network scored on the held-out set (40 scenes of data seed 901)
# in one evaluation run per threshold, and tools/ablation_seeds.py's table of the seeds. (The
# shipped gprnet.pt is seed 1 run alone with --threads 2, whose sums run in another order: a
# rerun here is not bit-identical to it.)
# usage: tools/train_gprnet.sh [WORK_DIR [SEED...]]
#   writes WORK_DIR/VARIANT_sSEED.{pt,json,log}, eval_901{,_5cm}.json, seeds.md;
#   models/gprnet.pt is gprnet_s1.pt
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:-/tmp/gprmap_gprnet}"
shift || true
SEEDS=("${@:-1}")
GPRMAP="$ROOT/build/gprmap"
mkdir -p "$WORK"
export OPENBLAS_NUM_THREADS=1
weights=()
for seed in "${SEEDS[@]}"; do
  for pair in "gprnet no_tnet" "no_seg no_concat"; do
    for v in $pair; do
      name="${v}_s${seed}"
      "$GPRMAP" train gprnet -o "$WORK/$name.pt" --variant "$v" --scenes 600 --data-seed 11 \
        --steps 4500 --batch 16 --lr 1e-3 --seed "$seed" --chamfer l1 --threads 1 \
        --report "$WORK/$name.json" >"$WORK/$name.log" &
      weights+=(--weights "$name=$WORK/$name.pt")
    done
    wait
  done
done
"$GPRMAP" dataset completion -o "$WORK/heldout_901" --examples 40 --seed 901
"$GPRMAP" eval complete --data "$WORK/heldout_901" "${weights[@]}" --threads 2 --json \
  >"$WORK/eval_901.json"
"$GPRMAP" eval complete --data "$WORK/heldout_901" "${weights[@]}" --threads 2 --threshold-m 0.05 \
  --json >"$WORK/eval_901_5cm.json"
"$ROOT/tools/ablation_seeds.py" "$WORK/eval_901.json" "$WORK/eval_901_5cm.json" >"$WORK/seeds.md"
cat "$WORK/seeds.md"
