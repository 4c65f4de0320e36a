#!/usr/bin/env bash
# The paper's localization protocol in every soil over several scenes (one per evaluation seed),
# pooled per soil (models/netvlad.md, "Over many scenes"): 2000 database locations and 1000
# queries per scene, all four methods, the shipped weights. About 1-5 minutes per scene on one
# core; 42 scenes with the default seeds.
# usage: [REUSE=1] tools/eval_localize.sh [SEEDS] [WORK_DIR]   (SEEDS default 1,2,3,10,11,12,13)
# Writes WORK_DIR/<soil>.json (the pooled report with every scene's) and prints each soil's pool.
# (REUSE=1 reads the surveys an earlier run simulated into WORK_DIR instead of simulating again.)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SEEDS="${1:-1,2,3,10,11,12,13}"
WORK="${2:-/tmp/gprmap_eval_localize}"
GPRMAP="$ROOT/build/gprmap"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
mkdir -p "$WORK"
for soil in dry_sand wet_sand dry_clay wet_clay loamy_sand wet_loamy_sand; do
  "$GPRMAP" eval localize --soil "$soil" --db 2000 --queries 1000 --seeds "$SEEDS" \
    --work "$WORK/$soil" ${REUSE:+--reuse-simulations} --json >"$WORK/$soil.json.tmp"
  mv "$WORK/$soil.json.tmp" "$WORK/$soil.json"
  /usr/bin/python3 - "$WORK/$soil.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
m = r["methods"]
line = ", ".join(f"{k} {v['recall_at_1']:.3f} (worst {v['worst_recall_at_1']:.3f}, seed {v['worst_seed']})"
                 for k, v in sorted(m.items()))
c = r["paired"].get("netvlad_vs_correlation")
split = f"; NetVLAD / correlation only: {c['first_only']} / {c['second_only']}, p {c['p_value']:.2g}" if c else ""
print(f"{r['soil']} over seeds {r['seeds']}: {line}{split}")
PY
done
