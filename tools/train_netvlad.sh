#!/usr/bin/env bash
# Reproduces models/netvlad.pt: simulated training passes over eight random scenes of each of the
# six soils (data seeds 100, 1100, 2100, ...; evaluation uses seeds 1..99), triplet training with
# the hardest negative in each batch and fresh noise on every positive, then the paper's protocol
# per soil (models/netvlad.md). One libtorch thread, as the shipped weights were trained (another
# thread count gives other float sums, hence slightly other weights).
# usage: [REUSE=1] tools/train_netvlad.sh [OUTPUT.pt] [WORK_DIR]
# (REUSE=1 reads the surveys an earlier run simulated into WORK_DIR instead of simulating again.)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/models/netvlad.pt}"
WORK="${2:-/tmp/gprmap_netvlad}"
GPRMAP="$ROOT/build/gprmap"
export OPENBLAS_NUM_THREADS=1
"$GPRMAP" train netvlad -o "$OUT" --soils all --scenes 8 --traces 800 --data-seed 100 \
  --steps 12000 --batch 48 --lr 1e-3 --margin 0.2 --negative-exclusion-m 0.035 --run-length 1 \
  --seed 1 --threads 1 \
  --work "$WORK/data" ${REUSE:+--reuse-simulations}
for soil in dry_sand wet_sand dry_clay wet_clay loamy_sand wet_loamy_sand; do
  "$GPRMAP" eval localize --soil "$soil" --db 2000 --queries 200 --seed 1 --weights "$OUT" \
    --work "$WORK/eval_$soil" ${REUSE:+--reuse-simulations} --json >"$WORK/eval_$soil.json"
done
