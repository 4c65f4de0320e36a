#!/usr/bin/env bash
# End-to-end tests of the completion commands: dataset completion, eval complete (the shipped
# GPRNet against the baselines, JSON for scripts), a training smoke run, the main job with
# completion (the store holds dense, labelled objects), and bad input.
# usage: test_cli_complete.sh PATH/TO/gprmap SOURCE_DIR
set -u
GPRMAP="$1"
SRC="$2"
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
JSON_PY=/usr/bin/python3

# --- data and evaluation ---
"$GPRMAP" dataset completion -o "$WORK/data" --examples 4 --seed 903 >"$WORK/data.txt"
check "dataset completion writes its index and examples" "$JSON_PY -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d[\"examples\"]) == 4 and d[\"seed\"] == 903' '$WORK/data/completion_set.json' && head -c 3 '$WORK/data/scene_0003/sparse.ply' | grep -q ply"
"$GPRMAP" eval complete --data "$WORK/data" --json >"$WORK/eval.json" 2>"$WORK/stderr"
check "eval complete --json: gprnet, primitives and sparse with the metrics" "$JSON_PY -c '
import json,sys
r=json.load(open(sys.argv[1])); m=r[\"methods\"]
assert set(m) == {\"gprnet\", \"primitives\", \"sparse\"} and r[\"threshold_m\"] == 0.02 and r[\"examples\"] == 4
for k in (\"cd_l2\", \"pred_gt\", \"gt_pred\", \"f_score\", \"miou\"): assert k in m[\"gprnet\"]
assert abs(m[\"gprnet\"][\"cd_l2\"] - m[\"gprnet\"][\"pred_gt\"] - m[\"gprnet\"][\"gt_pred\"]) < 1e-6
assert m[\"sparse\"][\"miou\"] is None and m[\"gprnet\"][\"f_score\"] > m[\"sparse\"][\"f_score\"]
assert m[\"gprnet\"][\"gt_pred\"] < m[\"sparse\"][\"gt_pred\"]
' '$WORK/eval.json'"
check "eval complete --json: each example's metrics, whose mean is the method's" "$JSON_PY -c '
import json,sys
m=json.load(open(sys.argv[1]))[\"methods\"]
for name, r in m.items():
    x=r[\"per_example\"]
    assert [e[\"example\"] for e in x] == [\"scene_%04d\" % i for i in range(4)], name
    for k in (\"cd_l2\", \"f_score\"):
        v=[e[k] for e in x if e[k] is not None]
        assert v and abs(sum(v) / len(v) - r[k]) < 1e-9 * max(1, r[k]), (name, k)
' '$WORK/eval.json'"
# The 4 scenes hold 5 lone false detections: without the corroboration rule both methods
# complete them and their far points (pred_gt) grow (measured: GPRNet 270 -> 1805 cm2, the
# primitives 227 -> 856).
"$GPRMAP" eval complete --data "$WORK/data" --corroboration-radius-m 0 --no-sparse --json \
  >"$WORK/eval_off.json" 2>"$WORK/stderr"
check "eval complete --corroboration-radius-m 0: lone apexes completed, far points grow" "$JSON_PY -c '
import json,sys
on=json.load(open(sys.argv[1]))[\"methods\"]; off=json.load(open(sys.argv[2]))[\"methods\"]
for k in (\"gprnet\", \"primitives\"): assert off[k][\"pred_gt\"] > 2 * on[k][\"pred_gt\"], k
' '$WORK/eval.json' '$WORK/eval_off.json'"
"$GPRMAP" eval complete --data "$WORK/data" --threshold-m 0.05 --no-sparse >"$WORK/eval.txt"
check "eval complete prints a table" 'grep -q "^gprnet" "$WORK/eval.txt" && grep -q "^primitives" "$WORK/eval.txt" && ! grep -q "^sparse" "$WORK/eval.txt"'
"$GPRMAP" eval complete --data "$WORK/data" --no-sparse --predictions "$WORK/pred" >/dev/null 2>"$WORK/stderr"
check "eval complete --predictions: each method's completion of each example as PLY, index last" "$JSON_PY -c '
import json,os,sys
d=sys.argv[1]; index=json.load(open(os.path.join(d, \"predictions.json\")))
assert index[\"methods\"] == [\"gprnet\", \"primitives\"], index
assert [e[\"example\"] for e in index[\"examples\"]] == [\"scene_%04d\" % i for i in range(4)]
for m in index[\"methods\"]:
    for e in index[\"examples\"]:
        head=open(os.path.join(d, m, e[\"file\"]), \"rb\").read(400).decode(\"latin-1\")
        n=int(head.split(\"element vertex \")[1].split()[0])
        assert head.startswith(\"ply\") and n > 0, (m, e, n)
' '$WORK/pred'"
expect_error "eval complete --predictions into an existing folder" "predictions folder $WORK/pred already exists" \
  eval complete --data "$WORK/data" --no-sparse --predictions "$WORK/pred"
expect_error "eval complete --predictions with a network name that is no file name" "network name 'a/b' is no plain file name" \
  eval complete --data "$WORK/data" --weights "a/b=$SRC/models/gprnet.pt" --predictions "$WORK/pred2"
check "... and nothing written for it" '[ ! -e "$WORK/pred2" ]'
expect_error "eval complete with a network name given twice" "method name 'primitives' used twice" \
  eval complete --data "$WORK/data" --weights "primitives=$SRC/models/gprnet.pt"
"$GPRMAP" dataset completion -o "$WORK/more" --examples 1 --seed 904 >/dev/null
"$GPRMAP" eval complete --data "$WORK/data" --data "$WORK/more/" --no-primitives --json \
  >"$WORK/eval_two.json" 2>"$WORK/stderr"
check "eval complete with two --data: scored as one set, examples named by their set" "$JSON_PY -c '
import json,sys
one=json.load(open(sys.argv[1])); two=json.load(open(sys.argv[2]))
x=two[\"methods\"][\"gprnet\"][\"per_example\"]
assert two[\"examples\"] == 5 and [e[\"example\"] for e in x] == [\"data/scene_%04d\" % i for i in range(4)] + [\"more/scene_0000\"]
assert [e[\"cd_l2\"] for e in x[:4]] == [e[\"cd_l2\"] for e in one[\"methods\"][\"gprnet\"][\"per_example\"]]
' '$WORK/eval.json' '$WORK/eval_two.json'"
expect_error "eval complete with the same data set twice" "example data/scene_0000 is already in another data set" \
  eval complete --data "$WORK/data" --data "$WORK/data"

# --- training smoke test ---
"$GPRMAP" train gprnet -o "$WORK/smoke.pt" --variant no_tnet --scenes 4 --steps 3 --batch 4 \
  --report "$WORK/smoke.json" >"$WORK/train.txt"
check "train gprnet writes weights and a report" "[ -s '$WORK/smoke.pt' ] && $JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"variant\"] == \"no_tnet\" and r[\"steps\"] == 3 and r[\"chamfer_loss\"] == \"l1\" and r[\"last_chamfer_cm\"] > 0' '$WORK/smoke.json'"
"$GPRMAP" eval complete --data "$WORK/data/scene_0000" --weights "no_tnet=$WORK/smoke.pt" --no-primitives --json >"$WORK/eval1.json"
check "eval complete on one example folder with other weights" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert set(r[\"methods\"]) == {\"no_tnet\", \"sparse\"} and r[\"examples\"] == 1' '$WORK/eval1.json'"

# --- the main job with completion ---
"$GPRMAP" simulate "$SRC/examples/scenes/street_crossing.json" \
  --plan "$SRC/examples/surveys/street_crossing_grid.json" --mode fast -o "$WORK/survey" >/dev/null
"$GPRMAP" run "$WORK/survey" --store "$WORK/store" --method truth --out "$WORK/run" --json >"$WORK/run.json"
check "run completes with GPRNet by default: dense points fused" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"completion\"] == \"gprnet\" and r[\"dense_points\"] > 1000 and r[\"store_cells_per_class\"][\"pipe\"] > 100' '$WORK/run.json'"
"$GPRMAP" run "$WORK/survey" --store "$WORK/store_p" --method truth --complete primitives --out "$WORK/run_p" >"$WORK/run_p.txt"
check "run --complete primitives" 'grep -q "completion primitives:" "$WORK/run_p.txt"'

# --- a completion set from a survey's detected apexes (the sparse cloud the method makes) ---
"$GPRMAP" dataset completion --from-surveys "$WORK/survey" -o "$WORK/detected" >"$WORK/detected.txt"
check "dataset completion --from-surveys: ParNet's apexes of the four lines, matched to objects" "$JSON_PY -c '
import json,sys
d=json.load(open(sys.argv[1])); e=d[\"examples\"]
assert len(e) == 1 and d[\"options\"][\"apexes\"] == \"parnet\" and 9 <= e[0][\"sparse_points\"] <= 13 and e[0][\"dense_points\"] > 1000
' '$WORK/detected/completion_set.json' && grep -q 'by parnet' '$WORK/detected.txt'"
"$GPRMAP" eval complete --data "$WORK/detected" --no-primitives --json >"$WORK/eval_detected.json"
check "eval complete on the detected set: GPRNet covers more of the truth than the apexes" "$JSON_PY -c '
import json,sys; m=json.load(open(sys.argv[1]))[\"methods\"]; assert m[\"gprnet\"][\"gt_pred\"] < m[\"sparse\"][\"gt_pred\"]
' '$WORK/eval_detected.json'"
"$GPRMAP" train gprnet -o "$WORK/mixed.pt" --scenes 4 --steps 3 --batch 4 --detected-data "$WORK/detected" \
  --detected-share 0.5 --report "$WORK/mixed.json" >"$WORK/mixed.txt"
check "train gprnet --detected-data mixes the detected set in" "[ -s '$WORK/mixed.pt' ] && grep -q '1 scenes of detected apexes, 50 %' '$WORK/mixed.txt' && $JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"detected_share\"] == 0.5 and len(r[\"detected_data\"]) == 1' '$WORK/mixed.json'"
"$GPRMAP" train gprnet -o "$WORK/seg_only.pt" --scenes 4 --steps 3 --batch 4 --detected-data "$WORK/detected" \
  --detected-share 1 --detected-loss segmentation --report "$WORK/seg_only.json" >"$WORK/seg_only.txt"
check "train gprnet --detected-loss segmentation: detected patches add no completion loss" "grep -q '(segmentation loss only)' '$WORK/seg_only.txt' && $JSON_PY -c 'import json,sys; s=json.load(open(sys.argv[1])); m=json.load(open(sys.argv[2])); assert s[\"detected_loss\"] == \"segmentation\" and s[\"last_chamfer_cm\"] == 0 and s[\"last_segmentation\"] > 0 and m[\"detected_loss\"] == \"all\" and m[\"last_chamfer_cm\"] > 0' '$WORK/seg_only.json' '$WORK/mixed.json'"
"$GPRMAP" train gprnet -o "$WORK/cd_only.pt" --scenes 4 --steps 3 --batch 4 --detected-data "$WORK/detected" \
  --detected-share 1 --detected-loss completion --report "$WORK/cd_only.json" >"$WORK/cd_only.txt"
check "train gprnet --detected-loss completion: detected patches add no segmentation loss" "grep -q '(completion loss only)' '$WORK/cd_only.txt' && $JSON_PY -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s[\"detected_loss\"] == \"completion\" and s[\"last_segmentation\"] == 0 and s[\"last_chamfer_cm\"] > 0' '$WORK/cd_only.json'"
expect_error "train gprnet: a detected set that is not one" "sparse.ply: no such file" train gprnet -o "$WORK/x.pt" --steps 1 --detected-data "$WORK/survey"

# --- bad input ---
expect_error "eval complete: no such data" "neither a completion data set" eval complete --data "$WORK/nothing"
expect_error "eval complete: malformed --weights" "expected NAME=WEIGHTS" eval complete --data "$WORK/data" --weights justapath.pt
expect_error "eval complete: weights that are not there" "no such weights file" eval complete --data "$WORK/data" --weights "x=$WORK/none.pt"
printf 'not a network' >"$WORK/junk.pt"
expect_error "eval complete: weights that are not a network" "junk.pt" eval complete --data "$WORK/data" --weights "x=$WORK/junk.pt"
expect_usage_error "train gprnet: unknown variant" "train gprnet: --variant: pointnet not in {gprnet,no_tnet,no_seg,no_concat}" train gprnet -o "$WORK/x.pt" --variant pointnet --steps 1
expect_error "dataset completion: impossible object counts" "objects maximum" dataset completion -o "$WORK/d2" --objects 5:2
expect_usage_error "dataset completion: --from-surveys with a random scene's option" "excludes" dataset completion -o "$WORK/d3" --from-surveys "$WORK/survey" --seed 4
expect_error "dataset completion: --from-surveys of no survey" "neither a data set" dataset completion -o "$WORK/d3" --from-surveys "$WORK/nothing"
check "  ... and nothing was written" '[ ! -e "$WORK/d3" ]'
cp -r "$WORK/data/scene_0001" "$WORK/cut"
head -c 300 "$WORK/data/scene_0001/sparse.ply" >"$WORK/cut/sparse.ply"
expect_error "eval complete: a truncated sparse cloud" "sparse.ply" eval complete --data "$WORK/cut"
expect_error "run: missing GPRNet weights stop before the store" "no such weights file" run "$WORK/survey" --store "$WORK/s4" --gprnet-weights "$WORK/none.pt"
check "  ... and no store was made" '[ ! -e "$WORK/s4/tileset.json" ]'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
