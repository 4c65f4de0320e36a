#!/usr/bin/env bash
# tools/ablation_seeds.py on eval reports with known numbers: the per-variant mean, standard
# deviation and range over seeds, the seed-by-seed count against the full model, and bad input.
# usage: test_ablation_seeds.sh SOURCE_DIR
set -u
SCRIPT="$1/tools/ablation_seeds.py"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
passed=0
failed=0
check() { if eval "$2"; then passed=$((passed + 1)); echo "ok: $1"; else failed=$((failed + 1)); echo "FAILED: $1"; fi; }

m() { printf '{"cd_l2": %s, "pred_gt": %s, "gt_pred": %s, "f_score": %s, "miou": %s}' "$@"; }
cat >"$WORK/eval.json" <<JSON
{"threshold_m": 0.05, "examples": 40, "methods": {
 "gprnet_s1": $(m 200 150 50 0.62 0.25), "gprnet_s2": $(m 300 240 60 0.60 0.27),
 "no_tnet_s1": $(m 250 190 60 0.61 0.20), "no_tnet_s2": $(m 280 220 60 0.63 0.22),
 "no_seg_s1": $(m 260 200 60 0.60 null), "primitives": $(m 358 234 124 0.495 0.26)}}
JSON
/usr/bin/python3 "$SCRIPT" "$WORK/eval.json" >"$WORK/out.md" 2>"$WORK/err"
rc=$?
check "exit 0 and a table" '[ $rc -eq 0 ] && grep -q "^| method | seeds |" "$WORK/out.md"'
# gprnet CD mean 250, sd sqrt(((200-250)^2 + (300-250)^2) / 1) = 70.7; F mean 0.610, sd 0.014.
check "the full model's mean, sd and range over seeds 1,2" \
  'grep -qF "| gprnet | 1,2 | 250 ± 71 (200-300) |" "$WORK/out.md" && grep -qF "0.610 ± 0.014 (0.600-0.620)" "$WORK/out.md"'
check "a single seed and a missing mIoU" 'grep -qF "| no_seg | 1 | 260 |" "$WORK/out.md" && grep -q "| no_seg .* | - |$" "$WORK/out.md"'
check "an unseeded baseline" 'grep -qF "| primitives | - | 358 |" "$WORK/out.md"'
# no_tnet against gprnet: CD better in seed 1 only (200 < 250, 300 > 280), mean difference -15;
# F better in seed 1 only (0.62 > 0.61, 0.60 < 0.63), mean -0.010; mIoU better in both.
check "seed by seed against the full model" \
  'grep -qF -- "- no_tnet: CD 1/2 (-15)" "$WORK/out.md" && grep -qF "F 1/2 (-0.010), mIoU 2/2 (+0.050)" "$WORK/out.md"'
check "the single-seed ablation compared on its seed only" 'grep -qF -- "- no_seg: CD 1/1 (-60)" "$WORK/out.md"'

printf '{"methods": ' >"$WORK/truncated.json"
/usr/bin/python3 "$SCRIPT" "$WORK/truncated.json" >"$WORK/out2" 2>"$WORK/err"
rc=$?
check "a truncated report: one line naming the file, exit 1" \
  '[ $rc -eq 1 ] && [ "$(wc -l <"$WORK/err")" -eq 1 ] && grep -q "truncated.json" "$WORK/err"'
echo '{"foo": 1}' >"$WORK/other.json"
/usr/bin/python3 "$SCRIPT" "$WORK/other.json" >"$WORK/out2" 2>"$WORK/err"
rc=$?
check "a JSON file that is no eval report" '[ $rc -eq 1 ] && grep -q "other.json: not a .gprmap eval complete --json. report" "$WORK/err"'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
