#!/usr/bin/env bash
# End-to-end tests of the gprmap command line: real files in, real files out, checked with HDF5's
# own h5dump; bad input gives one error line, a non-zero exit code and no output file.
# usage: test_cli.sh PATH/TO/gprmap REFERENCE_DIR
set -u
GPRMAP="$1"
REF="$2/gprmax"
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"

# --- help and version ---
check "--version" '[ "$("$GPRMAP" --version)" = "0.1.0" ]'
check "--help lists subcommands" '"$GPRMAP" --help | grep -q simulate'
check "simulate --help" '"$GPRMAP" simulate --help | grep -q -- "--threads"'
check "plot --help" '"$GPRMAP" plot --help | grep -q -- "--component"'
check "no subcommand is an error" '! "$GPRMAP" >/dev/null 2>&1'

# --- simulate: single-run layout ---
"$GPRMAP" simulate "$REF/ascan_pipe_sand.in" -o "$WORK/a.out" >"$WORK/log" 2>&1
check "simulate A-scan exits 0" '[ $? -eq 0 ] && [ -f "$WORK/a.out" ]'
check "A-scan Iterations attribute" 'h5dump -a Iterations "$WORK/a.out" | grep -q "(0): 1189"'
check "A-scan nx_ny_nz attribute" 'h5dump -a nx_ny_nz "$WORK/a.out" | grep -q "(0): 200, 140, 1"'
check "A-scan receiver name" 'h5dump -a /rxs/rx1/Name "$WORK/a.out" | grep -q "Rx(105,112,0)"'
check "A-scan Ez is float32 (1189)" 'h5dump -H -d /rxs/rx1/Ez "$WORK/a.out" | grep -q "H5T_IEEE_F32LE" && h5dump -H -d /rxs/rx1/Ez "$WORK/a.out" | grep -q "( 1189 )"'
check "A-scan source position" 'h5dump -a /srcs/src1/Position "$WORK/a.out" | grep -q "(0): 0.475, 0.56, 0"'

# --- simulate: merged layout with positions ---
"$GPRMAP" simulate "$REF/bscan_pipe_sand.in" -o "$WORK/b.out" -n 3 --threads 2 --png "$WORK/b.png" >"$WORK/log" 2>&1
check "simulate B-scan exits 0" '[ $? -eq 0 ]'
check "B-scan Ez shape (1189, 3)" 'h5dump -H -d /rxs/rx1/Ez "$WORK/b.out" | grep -q "( 1189, 3 )"'
check "B-scan receiver positions" 'h5dump -d /rxs/rx1/Positions "$WORK/b.out" | grep -q "0.265, 0.56, 0"'
check "B-scan source positions" 'h5dump -d /srcs/src1/Positions "$WORK/b.out" | grep -q "0.215, 0.56, 0"'
check "B-scan srcsteps in cells" 'h5dump -a srcsteps "$WORK/b.out" | grep -q "(0): 4, 0, 0"'
check "B-scan picture is a PNG" '[ "$(head -c 4 "$WORK/b.png" | tail -c 3)" = "PNG" ]'
check "simulate reports speed" 'grep -q "million cell updates/s" "$WORK/log"'

# --- plot ---
"$GPRMAP" plot "$REF/bscan_pipe_sand_merged.out" -o "$WORK/p.png" >/dev/null 2>&1
check "plot a gprMax file" '[ $? -eq 0 ] && [ "$(head -c 4 "$WORK/p.png" | tail -c 3)" = "PNG" ]'
expect_error "plot a missing file" "no such file" plot "$WORK/none.out" -o "$WORK/out.png"
# Command lines CLI11 rejects: one line naming the command and the option, exit code 2.
expect_usage_error "usage: a value out of range" "eval complete: --corroboration-radius-m: must be in [0, 100], got -1" eval complete --data "$WORK" --corroboration-radius-m -1
expect_usage_error "usage: a name not among the choices" "train gprnet: --chamfer: l3 not in" train gprnet -o "$WORK/out.out" --chamfer l3
expect_usage_error "usage: a required argument missing" "see gprmap detect --help" detect
expect_usage_error "usage: no subcommand" "A subcommand is required (see gprmap --help)"
expect_usage_error "usage: an unknown command" "unknown command 'nosuch' (see gprmap --help)" nosuch
expect_usage_error "usage: an unknown subcommand" "unknown command 'eval nosuch' (see gprmap eval --help)" eval nosuch
"$GPRMAP" info --help >"$WORK/help.txt" 2>&1
check "--help still prints the usage, exit code 0" '[ $? -eq 0 ] && grep -q "^Usage: gprmap info" "$WORK/help.txt"'

# --- info and convert on real files ---
REAL="$2/realdata"
"$GPRMAP" info "$REAL/GPRPy_GSSI/FILE____032.DZT" --json >"$WORK/info.json" 2>&1
check "info --json DZT" 'grep -q "\"format\": \"DZT\"" "$WORK/info.json" && grep -q "\"traces\": 1040" "$WORK/info.json" && grep -q "\"frequency_mhz\": 400.0" "$WORK/info.json" && grep -q "\"has_gnss\": false" "$WORK/info.json"'
"$GPRMAP" info "$REAL/GPRPy_SnS_ComOffs/XLINE00.DT1" --json >"$WORK/info.json" 2>&1
check "info --json DT1" 'grep -q "\"samples\": 1500" "$WORK/info.json" && grep -q "\"time_window_ns\": 1200.0" "$WORK/info.json"'
"$GPRMAP" info "$REAL/ImpDAR_MALA/ten_col.rd3" >"$WORK/info.txt" 2>&1
check "info text RD3" 'grep -q "500_shielded_egrip" "$WORK/info.txt" && grep -q "traces *10" "$WORK/info.txt"'
"$GPRMAP" info "$REAL/GPRPy_GSSI/FILE____032.DZT" --json >"$WORK/info_dzt.json" 2>&1
check "info: the DZT header's permittivity" 'grep -q "\"relative_permittivity\": 6.0" "$WORK/info_dzt.json"'
check "info: the MALA header's time window and sampling frequency disagree, said" 'grep -q "TIMEWINDOW 422.061 ns disagrees with SAMPLES / FREQUENCY (512 / 2426.19 MHz = 211 ns)" "$WORK/info.txt"'
# The GSSI line: every depth rests on one fit (0.20 m/ns) against the header's permittivity 6
# (0.122 m/ns); detect says so. Boxes stay within the 48 ns record; unfitted detections have no
# apparent velocity or uncertainty of their own.
"$GPRMAP" detect "$REAL/GPRPy_GSSI/FILE____032.DZT" --json >"$WORK/dzt.json" 2>"$WORK/dzt.err"
check "detect on the GSSI line: the header's velocity against the fitted one" 'grep -q "from the 0.1224 m/ns of the header.s permittivity 6; if the fit is wrong" "$WORK/dzt.err"'
"$GPRMAP" detect "$REAL/GPRPy_GSSI/FILE____032.DZT" --offset-m 5 >/dev/null 2>"$WORK/dzt5.err"
check "detect: a time no depth explains with the offset given is said" 'grep -q "arrives no later than a reflection from the surface would with an offset of 5.000 m" "$WORK/dzt5.err"'
check "detect on the GSSI line: boxes within the record, unfitted fields null" "/usr/bin/python3 - '$WORK/dzt.json' <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d and all(0.0 <= h['box'][2] <= h['box'][3] <= 48.0 for h in d), [h['box'] for h in d]
assert any(not h['fitted'] for h in d)
for h in d:
    if not h['fitted']:
        assert h['apparent_velocity_m_per_ns'] is None and h['depth_sigma_m'] is None and h['velocity_sigma_m_per_ns'] is None, h
    else:
        assert h['apparent_velocity_m_per_ns'] > 0 and h['depth_sigma_m'] > 0, h
PY"
"$GPRMAP" convert "$REAL/GPRPy_GSSI/FILE____032.DZT" -o "$WORK/dzt.sgy" >/dev/null 2>&1 &&
  "$GPRMAP" convert "$WORK/dzt.sgy" -o "$WORK/dzt.out" >/dev/null 2>&1
check "convert DZT -> SEG-Y -> HDF5" 'h5dump -H -d /rxs/rx1/Ez "$WORK/dzt.out" | grep -q "( 512, 1040 )"'
"$GPRMAP" plot "$REAL/ImpDAR_MALA/ten_col.rd3" -o "$WORK/rd3.png" >/dev/null 2>&1
check "plot a MALA file" '[ "$(head -c 4 "$WORK/rd3.png" | tail -c 3)" = "PNG" ]'
head -c 5000 /dev/urandom >"$WORK/noise.dzt"
expect_error "info on random bytes" "noise.dzt" info "$WORK/noise.dzt"
expect_error "convert to a format gprmap does not write" "convert writes gprMax HDF5" convert "$REAL/ImpDAR_MALA/ten_col.rd3" -o "$WORK/x.dzt"
expect_error "plot: a picture not named .png" "name the file .png" plot "$REAL/ImpDAR_MALA/ten_col.rd3" -o "$WORK/rd3.jpg"
check "no picture after the refusal" '[ ! -e "$WORK/rd3.jpg" ]'
# A recording cut short: the whole traces are read, the rest reported.
head -c 532992 "$REAL/GPRPy_GSSI/FILE____032.DZT" >"$WORK/half.DZT"
"$GPRMAP" info "$WORK/half.DZT" >"$WORK/half.txt" 2>"$WORK/half.err"
check "info: a DZT cut mid-trace keeps its 519 whole traces and says so" 'grep -q "traces *519 (and 512 bytes of a partial trace, left out)" "$WORK/half.txt" && grep -q "half.DZT: ends 512 bytes into a trace" "$WORK/half.err"'
cp "$REAL/GPRPy_SnS_ComOffs/XLINE00.DT1" "$WORK/neg.DT1"
sed 's/^\(NOMINAL FREQUENCY *= *\).*/\1-50/' "$REAL/GPRPy_SnS_ComOffs/XLINE00.HD" >"$WORK/neg.HD"
expect_error "info: a DT1 header with a negative frequency" "neg.HD: NOMINAL FREQUENCY = -50 is impossible" info "$WORK/neg.DT1"

# --- process ---
cat >"$WORK/chain.json" <<'JSON'
[{"step": "time_zero", "method": "peak"}, {"step": "background_removal"},
 {"step": "kirchhoff_migration", "velocity_m_per_ns": 0.173, "trace_spacing_m": 0.02}]
JSON
"$GPRMAP" process "$REF/bscan_pipe_sand_merged.out" --chain "$WORK/chain.json" -o "$WORK/mig.out" >"$WORK/log" 2>&1
check "process a chain" 'grep -q "after 3 step(s): time_zero, background_removal, kirchhoff_migration" "$WORK/log" && h5dump -H -d /rxs/rx1/Ez "$WORK/mig.out" | grep -q ", 30 )"'
check "process --list" '"$GPRMAP" process --list | grep -q stolt_migration'
echo '[{"step": "bandpass", "low_mhz": 100}]' >"$WORK/bad_chain.json"
expect_error "chain missing a parameter" "bad_chain.json: /0: required field 'high_mhz' is missing" process "$REF/bscan_pipe_sand_merged.out" --chain "$WORK/bad_chain.json" -o "$WORK/out.out"
echo '[{"step": "dewow",' >"$WORK/broken.json"
expect_error "malformed chain JSON" "broken.json: malformed JSON" process "$REF/bscan_pipe_sand_merged.out" --chain "$WORK/broken.json" -o "$WORK/out.out"

# --- scenes and surveys ---
EX="$(dirname "$0")/../../examples"
"$GPRMAP" scene random --seed 7 --soil wet_clay --objects 2:4 -o "$WORK/s1.json" --plan-out "$WORK/p1.json" >/dev/null 2>&1
"$GPRMAP" scene random --seed 7 --soil wet_clay --objects 2:4 -o "$WORK/s2.json" >/dev/null 2>&1
expect_usage_error "scene random: --objects of another form" "scene random: --objects: must be MIN:MAX, got '2:6:7'" scene random --seed 7 --objects 2:6:7 -o "$WORK/out.out"
expect_usage_error "scene random: an unknown soil" "scene random: --soil: unknown soil 'mud'" scene random --seed 7 --soil mud -o "$WORK/out.out"
expect_usage_error "scene random: an extent of two numbers" "scene random: --extent: takes X,Y,DEPTH in metres" scene random --seed 7 --extent 4,4 -o "$WORK/out.out"
expect_usage_error "scene random: a seed of 2^64" "scene random: --seed: must be an integer from 0 to 18446744073709551615, got 18446744073709551616" scene random --seed 18446744073709551616 -o "$WORK/out.out"
expect_usage_error "scene random: a seed in hexadecimal" "scene random: --seed: must be an integer from 0 to 18446744073709551615, got 0x10" scene random --seed 0x10 -o "$WORK/out.out"
"$GPRMAP" scene random --seed 18446744073709551615 -o "$WORK/s_max.json" >/dev/null 2>&1
check "scene random: the largest seed is taken" "test -s '$WORK/s_max.json'"
expect_usage_error "train gprnet: a learning rate above 1" "train gprnet: --lr: must be in [1e-07, 1], got 2" train gprnet -o "$WORK/out.pt" --lr 2
expect_usage_error "train netvlad: a learning rate above 1" "train netvlad: --lr: must be in [1e-07, 1], got 2" train netvlad -o "$WORK/out.pt" --lr 2
expect_usage_error "train parnet: a negative step limit" "train parnet: --max-steps: Value -1 not in range 0 to 100000000" train parnet --data "$WORK" -o "$WORK/out.pt" --max-steps -1
expect_usage_error "dataset make: an antenna of 5 MHz" "dataset make: --frequency-mhz: must be in [10, 10000], got 5" dataset make --scenes 1 --seed 1 --frequency-mhz 5 -o "$WORK/out.out"
expect_usage_error "train apex-classifier: no augmented rounds" "train apex-classifier: --rounds: Value 0 not in range 1 to 1000" train apex-classifier --data "$WORK" -o "$WORK/out.pt" --rounds 0
expect_usage_error "train apex-classifier: label smoothing above 0.5" "train apex-classifier: --label-smoothing: must be in [0, 0.5], got 0.7" train apex-classifier --data "$WORK" -o "$WORK/out.pt" --label-smoothing 0.7
expect_usage_error "dataset make: one line each way" "dataset make: --lines: Value 1 not in range 2 to 100" dataset make --scenes 1 --seed 1 --lines 1 -o "$WORK/out.out"
expect_usage_error "an unknown log level" "--log-level: loud not in {debug,info,warning,error,off}" --log-level loud info "$REF/bscan_pipe_sand_merged.out"
check "scene random is reproducible" 'cmp -s "$WORK/s1.json" "$WORK/s2.json" && grep -q "wet_clay" "$WORK/s1.json" && grep -q "grid" "$WORK/p1.json"'
"$GPRMAP" simulate "$EX/scenes/two_parallel_pipes.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/survey" >"$WORK/log" 2>&1
check "simulate a scene along a plan" 'grep -q "traces/s" "$WORK/log" && [ -f "$WORK/survey/manifest.json" ] && h5dump -H -d /rxs/rx1/Ez "$WORK/survey/line_000.out" | grep -q ", 41 )"'
cp "$EX/scenes/two_parallel_pipes.json" "$WORK/scene_ok.json"
sed 's/"radius_m": 0.05, "material": "steel"/"radius_m": -0.05, "material": "steel"/' "$WORK/scene_ok.json" >"$WORK/neg.json"
expect_error "scene with a negative radius" "neg.json: /objects/0/radius_m: must be > 0" simulate "$WORK/neg.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out"
sed 's/"preset": "dry_sand"/"preset": "bog"/' "$WORK/scene_ok.json" >"$WORK/soil.json"
expect_error "scene with an unknown soil" "unknown soil 'bog'" simulate "$WORK/soil.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out"
sed 's/"class": "pipe"/"class": "tunnel"/' "$WORK/scene_ok.json" >"$WORK/cls.json"
expect_error "scene with an unknown class" "unknown class 'tunnel'" simulate "$WORK/cls.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out"
sed 's/\[0.8, 1.0, -0.35\]/[0.8, 1.5, -0.35]/' "$WORK/scene_ok.json" >"$WORK/out_of.json"
expect_error "scene object outside the extent" "outside the scene's extent" simulate "$WORK/out_of.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out"
sed 's/"end_m": \[1.8, 0.5\]/"end_m": [2.5, 0.5]/' "$EX/surveys/two_parallel_pipes_line.json" >"$WORK/plan_out.json"
expect_error "plan line outside the scene" "plan_out.json: /lines/0: line from" simulate "$WORK/scene_ok.json" --plan "$WORK/plan_out.json" -o "$WORK/out.out"
echo '{"extent": ' >"$WORK/broken_scene.json"
expect_error "malformed scene JSON" "broken_scene.json: malformed JSON" simulate "$WORK/broken_scene.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out"
"$GPRMAP" dataset make --scenes 1 --seed 2 --extent-m 1.2 --lines 2 --objects 1:2 --mode fast -o "$WORK/ds" >"$WORK/log" 2>&1
check "dataset make (fast mode)" 'grep -q "traces/s" "$WORK/log" && [ -f "$WORK/ds/dataset.json" ] && [ -f "$WORK/ds/scene_0000/manifest.json" ]'
# Fast-mode lines run side by side: the same files on one thread as on two (HDF5 by value).
"$GPRMAP" dataset make --scenes 1 --seed 2 --extent-m 1.2 --lines 2 --objects 1:2 --mode fast --threads 1 -o "$WORK/ds1" >"$WORK/log" 2>&1
"$GPRMAP" dataset make --scenes 1 --seed 2 --extent-m 1.2 --lines 2 --objects 1:2 --mode fast --threads 2 -o "$WORK/ds2" >>"$WORK/log" 2>&1
same_survey() {
  local a="$1" b="$2" f
  for f in "$a"/*; do
    case "$f" in
      *.out) h5diff -q "$f" "$b/$(basename "$f")" >/dev/null || return 1 ;;
      *) cmp -s "$f" "$b/$(basename "$f")" || return 1 ;;
    esac
  done
  [ "$(ls "$a" | wc -l)" -eq "$(ls "$b" | wc -l)" ] && [ "$(ls "$a"/*.out | wc -l)" -eq 4 ]
}
check "fast-mode lines in parallel write what one thread writes" 'same_survey "$WORK/ds1/scene_0000" "$WORK/ds2/scene_0000"'
"$GPRMAP" dataset make --scenes 1 --seed 2 --extent-m 1.2 --lines 2 --objects 1:2 --mode fast --heterogeneity-percent 0:0 -o "$WORK/ds0" >"$WORK/log" 2>&1
check "dataset make with homogeneous soils" 'grep -q "\"heterogeneity_percent\": \[" "$WORK/ds0/dataset.json" && grep -q "\"eps_r_std\": 0.0" "$WORK/ds0/scene_0000/scene.json"'
expect_error "impossible heterogeneity range" "heterogeneity maximum" dataset make --scenes 1 --seed 2 --heterogeneity-percent 20:10 -o "$WORK/ds_bad"
# dataset relabel writes the ground truth again from the scenes and plans: the same files as made.
cp -r "$WORK/ds" "$WORK/ds_rl"
rm "$WORK/ds_rl/scene_0000/line_000_truth.json"
"$GPRMAP" dataset relabel "$WORK/ds_rl" >"$WORK/log" 2>&1
check "dataset relabel reproduces the data set's truth" 'grep -q "relabelled .*: 1 survey(s)" "$WORK/log" && [ -z "$(for f in "$WORK"/ds/scene_0000/line_*_truth.json "$WORK/ds/scene_0000/apexes_sparse.ply"; do cmp -s "$f" "$WORK/ds_rl/scene_0000/$(basename "$f")" || echo "$f"; done)" ]'
"$GPRMAP" dataset relabel "$WORK/ds_rl/scene_0000" >"$WORK/log" 2>&1
check "dataset relabel of one survey folder" 'grep -q "1 survey(s)" "$WORK/log" && cmp -s "$WORK/ds/scene_0000/line_001_truth.json" "$WORK/ds_rl/scene_0000/line_001_truth.json"'
/usr/bin/python3 -c 'import json,sys; p=sys.argv[1]; d=json.load(open(p)); d["grid"]["spacing_m"]=0.2; json.dump(d,open(p,"w"))' "$WORK/ds_rl/scene_0000/plan.json"
expect_error "dataset relabel: a plan that disagrees with the survey" "lines, but its plan has" dataset relabel "$WORK/ds_rl/scene_0000"
expect_error "dataset relabel: neither a data set nor a survey" "dataset.json" dataset relabel "$WORK"
expect_usage_error "unknown survey mode refused" "simulate: --mode: slow not in {full,fast}" simulate "$WORK/scene_ok.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out" --mode slow
expect_error "scene without a plan" "needs --plan" simulate "$WORK/scene_ok.json" -o "$WORK/out.out"

# --- bad input: one clear line, exit 1, no output ---
base='#domain: 0.5 0.4 0.005
#dx_dy_dz: 0.005 0.005 0.005
#time_window: 5e-9
#material: 6 0.01 1 0 soil
#waveform: ricker 1 1.5e9 w1
#rx: 0.25 0.3 0
#rx_steps: 0.01 0 0'
expect_error "missing model file" "no such file" simulate "$WORK/none.in" -o "$WORK/out.out"
model unknown.in "$base
#hertzian_dipole: z 0.2 0.3 0 w1
#snapshot: 0 0 0 1 1 1 0.1 0.1 0.1 1e-9 snap"
expect_error "unknown command" "unknown.in:9: #snapshot is not supported" simulate "$WORK/unknown.in" -o "$WORK/out.out"
model negative.in "$base
#hertzian_dipole: z 0.2 0.3 0 w1
#box: 0 0 0 0.5 -0.25 0.005 soil"
expect_error "negative size" "negative.in:9: #box: the upper corner" simulate "$WORK/negative.in" -o "$WORK/out.out"
model outside.in "$base
#hertzian_dipole: z 0.2 0.45 0 w1"
expect_error "source outside the domain" "outside.in:8: source at node (40, 90) is outside the domain" simulate "$WORK/outside.in" -o "$WORK/out.out"
model stepped.in "$base
#hertzian_dipole: z 0.2 0.3 0 w1
#src_steps: 0.001 0 0"
expect_error "receiver stepped out" "receiver is stepped out of the domain" simulate "$WORK/stepped.in" -o "$WORK/out.out" -n 40
model short.in "${base/5e-9/0.2e-9}
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "time window too short" "is too short" simulate "$WORK/short.in" -o "$WORK/out.out"
model long.in "${base/5e-9/1e-3}
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "time window too long" "iterations (dt" simulate "$WORK/long.in" -o "$WORK/out.out"
model long_iterations.in "${base/5e-9/4000000000}
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "time window of too many iterations" "a time window of 4e+09 iterations" simulate "$WORK/long_iterations.in" -o "$WORK/out.out"
model undefined.in "$base
#hertzian_dipole: z 0.2 0.3 0 w1
#cylinder: 0.25 0.15 0 0.25 0.15 0.005 0.02 steel"
expect_error "undefined material" "material 'steel' was never defined" simulate "$WORK/undefined.in" -o "$WORK/out.out"
model threed.in "${base/0.4 0.005/0.4 0.1}
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "3D domain" "20 cells thick in z" simulate "$WORK/threed.in" -o "$WORK/out.out"
model fine.in "$base
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "output folder missing" "does not exist" simulate "$WORK/fine.in" -o "$WORK/no/such/out.out"
expect_usage_error "impossible trace count refused" "simulate: --traces: Value 0 not in range 1 to" simulate "$WORK/fine.in" -o "$WORK/out.out" -n 0
model infinite.in "${base/6 0.01 1 0 soil/inf 0.01 1 0 soil}
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "an infinite permittivity" "infinite.in:4: #material: argument 1 ('inf') is not a finite number" simulate "$WORK/infinite.in" -o "$WORK/out.out"
model terahertz.in "${base/ricker 1 1.5e9/ricker 1 1e300}
#hertzian_dipole: z 0.2 0.3 0 w1"
expect_error "a waveform beyond 1 THz" "frequency must be > 0 and at most 1 THz" simulate "$WORK/terahertz.in" -o "$WORK/out.out"
# A picture named like a folder that exists: refused before the B-scan is written (no out.out).
mkdir "$WORK/picture.png"
expect_error "simulate --png onto a folder" "picture.png: is a folder, not a file" simulate "$WORK/fine.in" -o "$WORK/out.out" --png "$WORK/picture.png"
expect_error "simulate: --mode is a scene's" "--mode is for scenes" simulate "$WORK/fine.in" -o "$WORK/out.out" --mode fast
expect_error "simulate: --png is an input file's" "--png is for gprMax input files" simulate "$WORK/scene_ok.json" --plan "$EX/surveys/two_parallel_pipes_line.json" -o "$WORK/out.out" --png "$WORK/p.png"

# --- inputs that are not files, or too deep to walk ---
mkfifo "$WORK/pipe.out"
expect_error "a named pipe is refused, not read for ever" "pipe.out: is not a regular file" info "$WORK/pipe.out"
mkdir "$WORK/folder_chain.json"
expect_error "a folder given as a chain" "folder_chain.json: is a folder, not a file" process "$REF/bscan_pipe_sand_merged.out" --chain "$WORK/folder_chain.json" -o "$WORK/out.out"
/usr/bin/python3 -c 'import sys; open(sys.argv[1], "w").write("[{\"step\": \"dewow\", \"window_ns\": " + "[" * 100000 + "]" * 100000 + "}]")' "$WORK/deep.json"
mkdir "$WORK/folder.in"
expect_error "a folder given as a gprMax input file" "folder.in: is a folder, not a file" simulate "$WORK/folder.in" -o "$WORK/out.out"
expect_usage_error "a working folder that is a file" "eval localize: --work: '$WORK/fine.in' exists and is not a folder" eval localize --work "$WORK/fine.in"
sed 's/"trace_spacing_m": [0-9.]*/"trace_spacing_m": 1e-9/' "$EX/surveys/two_parallel_pipes_line.json" >"$WORK/plan_fine.json"
expect_error "a plan's trace spacing of a nanometre" "plan_fine.json: /trace_spacing_m: must be >= 0.0001" simulate "$WORK/scene_ok.json" --plan "$WORK/plan_fine.json" -o "$WORK/out.out"
expect_error "JSON nested 100000 deep" "deep.json: JSON nested deeper than 64 levels" process "$REF/bscan_pipe_sand_merged.out" --chain "$WORK/deep.json" -o "$WORK/out.out"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
