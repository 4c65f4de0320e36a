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
