#!/usr/bin/env bash
# End-to-end tests of detect, eval detect and train parnet: gprMax's reference B-scan in, JSON
# and pictures out; bad input gives one error line and a non-zero exit code.
# usage: test_cli_detect.sh PATH/TO/gprmap REFERENCE_DIR
set -u
GPRMAP="$1"
REF="$2/gprmax"
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
PIPE="$REF/bscan_pipe_sand_merged.out"
JSON_PY=/usr/bin/python3

# --- detect on gprMax's pipe in dry sand (geometry from bscan_pipe_sand.in) ---
# Both detectors find it where the .in file puts it (ParNet's figures are
# GprMaxReference.ShippedParNetFindsThePipeInDrySand's).
for method in parnet classical; do
  "$GPRMAP" detect "$PIPE" --method $method --trace-spacing-m 0.02 --offset-m 0.05 \
    --antenna-height-m 0.01 --json >"$WORK/$method.json" 2>"$WORK/stderr"
  check "detect --method $method exits 0" '[ $? -eq 0 ]'
done
for method in parnet classical; do
  check "detect $method: the pipe, fields as documented" "$JSON_PY - '$WORK/$method.json' <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d) == 1, d
h = d[0]
for k in ['apex_trace', 'apex_time_ns', 'x_m', 'depth_m', 'velocity_m_per_ns', 'radius_m', 'score', 'box', 'keypoints']:
    assert k in h, k
assert len(h['box']) == 4 and len(h['keypoints']) == 3 and all(len(k) == 2 for k in h['keypoints'])
assert abs(h['x_m'] - 0.30) < 0.01, h['x_m']
assert abs(h['depth_m'] - 0.21) < 0.02, h['depth_m']
assert abs(h['velocity_m_per_ns'] - 0.1731) < 0.0174, h['velocity_m_per_ns']
PY"
done
"$GPRMAP" detect "$PIPE" --method parnet --trace-spacing-m 0.02 --overlay "$WORK/overlay.png" >"$WORK/stdout" 2>&1
check "detect --overlay writes a PNG" '[ "$(head -c 4 "$WORK/overlay.png" | tail -c 3)" = "PNG" ]'
check "detect prints a summary" 'grep -q "hyperbola(s) by parnet (time zero" "$WORK/stdout"'

# --- detect's times on the file's own axis ---
# The same B-scan as SEG-Y whose text header puts its first sample at -5 ns (as a DT1's TIMEZERO
# does): the apex, box and keypoint times move by -5 ns, the depth does not.
"$GPRMAP" convert "$PIPE" -o "$WORK/axis.sgy" >/dev/null 2>&1
for zero in -5e-09 5e-09; do
  $JSON_PY - "$WORK/axis.sgy" "$WORK/axis$zero.sgy" "$zero" <<'PY'
import sys
b = bytearray(open(sys.argv[1], 'rb').read())
text = bytes(b[:3200]).decode('cp037')
i = text.index('GPRMAP TIME_ZERO_S 0 ')
field = 'GPRMAP TIME_ZERO_S ' + sys.argv[3]
b[:3200] = (text[:i] + field + text[i + len(field):]).encode('cp037')
open(sys.argv[2], 'wb').write(b)
PY
done
for f in axis axis-5e-09; do
  "$GPRMAP" detect "$WORK/$f.sgy" --trace-spacing-m 0.02 --offset-m 0.05 --json >"$WORK/$f.json" 2>/dev/null
done
check "detect: times on the data's axis, depths unchanged" "$JSON_PY - '$WORK/axis.json' '$WORK/axis-5e-09.json' <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert len(a) == len(b) == 1, (a, b)
a, b = a[0], b[0]
assert abs(b['apex_time_ns'] - a['apex_time_ns'] + 5.0) < 1e-6, (a['apex_time_ns'], b['apex_time_ns'])
assert all(abs(y - x + 5.0) < 1e-6 for x, y in zip(a['box'][2:], b['box'][2:])), (a['box'], b['box'])
assert all(abs(q[1] - p[1] + 5.0) < 1e-6 for p, q in zip(a['keypoints'], b['keypoints']))
assert abs(a['depth_m'] - b['depth_m']) < 1e-9
PY"
expect_error "detect: a time zero before the first sample" "a time zero of 2 ns (--time-zero-ns) lies before the record, which starts at 5 ns" detect "$WORK/axis5e-09.sgy" --trace-spacing-m 0.02 --time-zero-ns 2 --json

# --- bad input ---
expect_error "detect: merged gprMax file needs a spacing" "give --trace-spacing-m" detect "$PIPE"
expect_error "detect: missing file" "no_such.out" detect "$WORK/no_such.out" --trace-spacing-m 0.02
head -c 5000 "$PIPE" >"$WORK/truncated.out"
expect_error "detect: truncated file" "truncated.out" detect "$WORK/truncated.out" --trace-spacing-m 0.02
expect_error "detect: foreign weights" "not weights of the ParNet network" detect "$PIPE" --method parnet --trace-spacing-m 0.02 --weights "$PIPE"
expect_error "detect: a frequency the samples cannot hold" "impossible here" detect "$PIPE" --trace-spacing-m 0.02 --frequency-mhz 1e6
expect_usage_error "detect: a time zero that is not a number" "'nan' is not a finite number" detect "$PIPE" --trace-spacing-m 0.02 --time-zero-ns nan
expect_usage_error "detect: a zero trace spacing" "--trace-spacing-m: must be in [1e-05, 100] m, got 0" detect "$PIPE" --trace-spacing-m 0
expect_error "detect: a time zero beyond the record" "a time zero of 100 ns (--time-zero-ns) lies beyond the record" detect "$PIPE" --trace-spacing-m 0.02 --time-zero-ns 100
expect_usage_error "detect: a channel below 0" "detect: --channel: Value -1 not in range 0 to 1023" detect "$PIPE" --trace-spacing-m 0.02 --channel -1
expect_error "detect: an overlay not named .png" "name the file .png" detect "$PIPE" --trace-spacing-m 0.02 --overlay "$WORK/o.jpg"
expect_usage_error "detect: unknown method" "detect: --method: hough not in {parnet,classical}" detect "$PIPE" --method hough
expect_usage_error "detect: impossible velocity" "detect: --velocity: must be in [0.01, 0.3], got 3" detect "$PIPE" --trace-spacing-m 0.02 --velocity 3

# --- a tiny simulated survey: eval detect and train parnet ---
printf '%s\n' '{"name": "one pipe", "extent": {"x_m": 1.2, "y_m": 1.2, "depth_m": 0.8},
  "ground": {"type": "flat"}, "soil": {"preset": "dry_sand"}, "objects": [
  {"id": "pipe0", "class": "pipe", "shape": "cylinder", "material": "steel", "radius_m": 0.03,
   "p1_m": [0.6, 0.0, -0.3], "p2_m": [0.6, 1.2, -0.3]}]}' >"$WORK/scene.json"
printf '%s\n' '{"lines": [{"start_m": [0.1, 0.6], "end_m": [1.1, 0.6]}], "trace_spacing_m": 0.02,
  "frequency_mhz": 800, "offset_m": 0.05, "height_m": 0.02, "time_window_ns": 16,
  "anchor": {"latitude_deg": 52.0, "longitude_deg": 4.37, "height_m": 45.0, "heading_deg": 0.0}}' >"$WORK/plan.json"
"$GPRMAP" simulate "$WORK/scene.json" --plan "$WORK/plan.json" --mode fast -o "$WORK/survey" >/dev/null 2>&1
check "simulate a one-line survey" '[ -f "$WORK/survey/manifest.json" ]'
# A fast-mode file has no direct wave; it states its time zero, and detect takes it from there.
"$GPRMAP" detect "$WORK/survey/line_000.out" --json >"$WORK/fast.json" 2>"$WORK/stderr"
"$GPRMAP" detect "$WORK/survey/line_000.out" >"$WORK/fast.txt" 2>"$WORK/stderr"
check "detect on a fast-mode file: the file's time zero, the pipe where the truth has it" \
  "grep -q 'time zero 1.768 ns' '$WORK/fast.txt' && $JSON_PY - '$WORK/fast.json' '$WORK/survey/line_000_truth.json' <<'PY'
import json, sys
found = json.load(open(sys.argv[1]))
truth = json.load(open(sys.argv[2]))['hyperbolas'][0]
assert len(found) == 1 and abs(found[0]['apex_trace'] - truth['apex']['trace']) < 1.0, (found, truth)
PY"
"$GPRMAP" eval detect --data "$WORK/survey" --json >"$WORK/eval.json" 2>"$WORK/stderr"
check "eval detect --json: both methods scored, the classical finds the pipe" "$JSON_PY - '$WORK/eval.json' <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for m in ['parnet', 'classical']:
    s = d['methods'][m]
    assert s['labels'] == 1 and s['hits'] == 1 and s['f1'] == 1, (m, s)
s = d['methods']['classical']
# Found where it is; its depth is not yet within 2 cm here (a pipe multiple drags the line
# velocity down: see the issue note), so only the position is held to the truth.
assert s['hits'] == 1 and s['median_horizontal_error_cm'] < 3, s
assert d['pick_lag_periods'] == 0.12, d['pick_lag_periods']  # what the depths were made with
PY"
"$GPRMAP" eval detect --data "$WORK/survey" --method classical --min-label-contrast 1 --json \
  >"$WORK/eval_visible.json" 2>"$WORK/stderr"
check "eval detect --min-label-contrast: the visible pipe still counts" "$JSON_PY - '$WORK/eval_visible.json' <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))['methods']['classical']
assert s['min_label_contrast'] == 1 and s['faint_labels_left_out'] == 0 and s['labels'] == 1, s
PY"
"$GPRMAP" train parnet --data "$WORK/survey" -o "$WORK/p.pt" --epochs 2 --steps-per-epoch 3 \
  --batch 2 --threads 1 --report "$WORK/train.json" >"$WORK/stdout" 2>&1
check "train parnet writes weights and a report" '[ -s "$WORK/p.pt" ] && grep -q epoch_loss "$WORK/train.json"'
"$GPRMAP" detect "$WORK/survey/line_000.out" --weights "$WORK/p.pt" >/dev/null 2>&1
check "freshly trained weights load" '[ $? -eq 0 ]'
# --- classes: the apex classifier's, its training, and turning it off ---
check "eval detect: the classes of the hits" "$JSON_PY - '$WORK/eval.json' <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))['methods']['classical']['classes']
assert s['classified'] == 1 and sum(s['confusion']['pipe'].values()) == 1, s
PY"
"$GPRMAP" detect "$PIPE" --method classical --trace-spacing-m 0.02 --offset-m 0.05 --no-classes \
  --json >"$WORK/no_classes.json" 2>"$WORK/stderr"
check "detect: classes and their probabilities, or null with --no-classes" "$JSON_PY - '$WORK/classical.json' '$WORK/no_classes.json' <<'PY'
import json, sys
h = json.load(open(sys.argv[1]))[0]
assert h['class'] in ['pipe', 'cable', 'stone', 'board', 'void'], h['class']
p = h['class_probability']
assert set(p) == {'pipe', 'cable', 'stone', 'board', 'void'} and abs(sum(p.values()) - 1) < 1e-4, p
assert max(p, key=p.get) == h['class']
n = json.load(open(sys.argv[2]))[0]
assert n['class'] is None and n['class_probability'] is None, n
PY"
"$GPRMAP" train apex-classifier --data "$WORK/survey" -o "$WORK/a.pt" --rounds 2 --steps 5 \
  --batch 4 --threads 1 --min-label-contrast 0 --validate "$WORK/survey" \
  --report "$WORK/train_apex.json" >"$WORK/stdout" 2>&1
check "train apex-classifier writes weights and a report with its validation" '[ -s "$WORK/a.pt" ] && grep -q pipe_cable_accuracy "$WORK/train_apex.json"'
"$GPRMAP" detect "$WORK/survey/line_000.out" --classifier-weights "$WORK/a.pt" >/dev/null 2>&1
check "freshly trained classifier weights load" '[ $? -eq 0 ]'
expect_error "detect: foreign classifier weights" "p.pt" detect "$WORK/survey/line_000.out" --classifier-weights "$WORK/p.pt"
expect_error "detect: missing classifier weights" "no_such.pt" detect "$WORK/survey/line_000.out" --classifier-weights "$WORK/no_such.pt"
expect_error "train apex-classifier: no data" "neither a data set" train apex-classifier --data "$WORK" -o "$WORK/q.pt"
expect_error "train: no data" "neither a data set" train parnet --data "$WORK" -o "$WORK/q.pt"
expect_error "eval: not a survey" "neither a data set" eval detect --data "$WORK"
cp -r "$WORK/survey" "$WORK/no_lines"
$JSON_PY -c 'import json,sys; p=sys.argv[1]; m=json.load(open(p)); m["lines"]=[]; json.dump(m,open(p,"w"))' "$WORK/no_lines/manifest.json"
expect_error "eval: a survey with no lines" "no_lines: holds no lines" eval detect --data "$WORK/no_lines"
mkdir "$WORK/report_folder"
expect_error "train: a report named like a folder, before any training" "report_folder: is a folder, not a file" train parnet --data "$WORK/survey" -o "$WORK/q.pt" --epochs 1 --steps-per-epoch 1 --report "$WORK/report_folder"
check "train: no weights written on error" '[ ! -e "$WORK/q.pt" ]'

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
