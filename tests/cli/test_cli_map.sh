#!/usr/bin/env bash
# End-to-end tests of the mapping commands: run (the main job) on a simulated survey of the
# street-crossing example, query, merge, export (Draco files and stream, OctoMap), with the
# validators of the formats (vdb_print, OctoMap's convert_octree); bad input gives one error line,
# a non-zero exit code and an unchanged store.
# usage: test_cli_map.sh PATH/TO/gprmap SOURCE_DIR REFERENCE_DIR
set -u
GPRMAP="$1"
SRC="$2"
REF="$3"
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
JSON_PY=/usr/bin/python3

"$GPRMAP" simulate "$SRC/examples/scenes/street_crossing.json" \
  --plan "$SRC/examples/surveys/street_crossing_grid.json" --mode fast -o "$WORK/survey" >/dev/null
check "simulate the four-line survey" '[ -f "$WORK/survey/manifest.json" ]'

# --- run ---
"$GPRMAP" run "$WORK/survey" --store "$WORK/store" --method truth --complete none --survey-id grid \
  --out "$WORK/run" >"$WORK/run.txt" 2>"$WORK/stderr"
check "run exits 0" '[ $? -eq 0 ]'
check "run reports objects per class" 'grep -q "pipe   2 object(s)" "$WORK/run.txt" && grep -q "cable  1 object(s)" "$WORK/run.txt"'
check "run keeps every trace's NetVLAD descriptor" 'grep -q "524 netvlad descriptor(s)" "$WORK/run.txt"'
check "run writes report.json and sparse.ply" '[ -s "$WORK/run/report.json" ] && head -c 3 "$WORK/run/sparse.ply" | grep -q ply'
check "the store has its manifest and tiles" '[ -f "$WORK/store/tileset.json" ] && ls "$WORK/store/tiles/"*.vdb >/dev/null'
check "vdb_print reads every tile" 'for f in "$WORK/store/tiles/"*.vdb; do vdb_print -l "$f" | grep -q "Name: class" || exit 1; done'
"$GPRMAP" run "$WORK/survey" --store "$WORK/store" --method truth --complete none --survey-id grid --out "$WORK/run" >"$WORK/rerun.txt"
check "running again replaces the survey" 'grep -q "replacing the survey" "$WORK/rerun.txt"'
"$GPRMAP" run "$WORK/survey" --store "$WORK/detected" --out "$WORK/run_c" --json >"$WORK/detected.json"
# The default detector (ParNet) and completion (GPRNet): the three objects of the scene, each on
# most of the four lines (README: the cable on three), the velocity within 10 % of the sand's 0.172.
check "run --json: ParNet and GPRNet map the main, the PVC pipe and the cable" "$JSON_PY - '$WORK/detected.json' <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r['crs'] == 'EPSG:32631' and r['completion'] == 'gprnet', r
assert r['objects_per_class'] == {'pipe': 2, 'cable': 1}, r['objects_per_class']
assert 9 <= r['detections'] <= 12, r['detections']
assert abs(r['survey_velocity_m_per_ns'] - 0.172) < 0.0172, r['survey_velocity_m_per_ns']
cells = r['store_cells_per_class']
assert set(cells) == {'pipe', 'cable'} and cells['pipe'] > 1000 and cells['cable'] > 300, cells
PY"

# --- query ---
"$GPRMAP" query "$WORK/store" --json >"$WORK/summary.json"
check "query: a summary" "$JSON_PY -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s[\"surveys\"] == [\"grid\"] and s[\"cells_per_class\"][\"pipe\"] == 8 and s[\"cells_per_class\"][\"cable\"] == 4' '$WORK/summary.json'"
# The steel main's top, 0.37 m below the ground at scene (0.9, 1.2): WGS84 from the plan's anchor.
LATLON=$($JSON_PY -c "
import math
lat0, lon0, h0 = 52.0116, 4.3571, 45.0
# heading 90: scene +x is east, +y north (ENU, small offsets)
R = 6378137.0
lat = lat0 + math.degrees(1.2 / R)
lon = lon0 + math.degrees(0.9 / (R * math.cos(math.radians(lat0))))
print(f'{lat:.9f},{lon:.9f},{h0 - 0.371:.3f}')")
"$GPRMAP" query "$WORK/store" --at-wgs84 "$LATLON" --radius 0.1 --json >"$WORK/near.json"
check "query --at-wgs84 finds the main as pipe" "$JSON_PY -c 'import json,sys; c=json.load(open(sys.argv[1])); assert len(c) == 1 and c[0][\"class\"] == \"pipe\" and abs(c[0][\"depth_m\"] - 0.371) < 0.01' '$WORK/near.json'"
"$GPRMAP" query "$WORK/store" --class cable >"$WORK/cable.txt"
check "query --class cable" 'grep -q "^4 cell(s)" "$WORK/cable.txt"'

# --- merge ---
# A repeated survey of the street: the same data in another folder. Data already in the store
# under another id is fused again, with a warning naming the survey that holds it; the data's
# fingerprint tells, whatever the folder.
cp -r "$WORK/survey" "$WORK/survey_again"
cp -r "$WORK/store" "$WORK/twice"
"$GPRMAP" run "$WORK/survey" --store "$WORK/twice" --method truth --complete none --survey-id twice \
  --no-descriptors >/dev/null 2>"$WORK/twice.err"
check "run: the same data under a second id warns, naming the first" "grep -q \"holds the same data as survey 'grid'\" '$WORK/twice.err'"
check "run: the store keeps each survey's fingerprint" "$JSON_PY -c 'import json,sys; s=json.load(open(sys.argv[1]))[\"surveys\"]; f={x[\"id\"]: x[\"fingerprint\"] for x in s}; assert f[\"grid\"] == f[\"twice\"] and f[\"grid\"].startswith(\"crc32:\"), f' '$WORK/twice/tileset.json'"
"$GPRMAP" run "$WORK/survey_again" --store "$WORK/other" --method truth --complete none --survey-id repeat \
  --descriptors correlation --out "$WORK/run2" >/dev/null
"$GPRMAP" merge "$WORK/store" "$WORK/other" -o "$WORK/merged" >"$WORK/merge.txt" 2>"$WORK/merge.err"
check "merge: a copy of a survey's data under another id and folder warns" "grep -q \"survey_again holds the same data as survey 'grid'\" '$WORK/merge.err'"
check "merge -o: one commit, no superseded tiles, C's tiles counted" "$JSON_PY -c 'import json,sys; n=len(json.load(open(sys.argv[1]))[\"tiles\"]); assert \"{} tile(s) written\".format(n) in open(sys.argv[2]).read()' '$WORK/merged/tileset.json' '$WORK/merge.txt' && '$GPRMAP' verify '$WORK/merged' --json | $JSON_PY -c 'import json,sys; v=json.load(sys.stdin); assert v[\"unnamed_files\"] == 0, v'"
check "merge -o: a new store with both surveys" "[ \"\$('$GPRMAP' query '$WORK/merged' --json | $JSON_PY -c 'import json,sys; print(len(json.load(sys.stdin)[\"surveys\"]))')\" = 2 ]"
"$GPRMAP" query "$WORK/merged" --class pipe --json >"$WORK/merged_pipe.json"
check "merged: the same cells, more evidence" "$JSON_PY -c 'import json,sys; c=json.load(open(sys.argv[1])); assert len(c) == 8 and all(x[\"occupancy_log_odds\"] > 1.6 for x in c)' '$WORK/merged_pipe.json'"

# --- verify, remove ---
"$GPRMAP" verify "$WORK/merged" >"$WORK/verify.txt"
rc=$?
check "verify: an intact store, one summary line, exit 0" "[ $rc -eq 0 ] && [ \$(wc -l <'$WORK/verify.txt') -eq 1 ] && grep -q 'descriptor record(s) read' '$WORK/verify.txt'"
"$GPRMAP" verify "$WORK/merged" --json >"$WORK/verify.json"
"$GPRMAP" query "$WORK/merged" --json >"$WORK/merged_summary.json"
# Counted independently: the cells as query counts them, each of the two runs' 524 traces' records
# (one descriptor each, NetVLAD for grid, correlation for repeat), the tiles the manifest names.
check "verify --json: counts as the store's" "$JSON_PY - '$WORK/verify.json' '$WORK/merged_summary.json' '$WORK/merged/tileset.json' <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))
q = json.load(open(sys.argv[2]))
m = json.load(open(sys.argv[3]))
assert v['ok'] and v['problems'] == [], v
assert v['cells'] == sum(q['cells_per_class'].values()) == 12, (v['cells'], q['cells_per_class'])
assert v['descriptors'] == 2 * 524, v['descriptors']
assert v['tiles'] == len(m['tiles']), (v['tiles'], len(m['tiles']))
PY"
cp -r "$WORK/merged" "$WORK/damaged"
TILE=$($JSON_PY -c 'import json,sys; print(json.load(open(sys.argv[1]))["tiles"][0]["file"])' "$WORK/damaged/tileset.json")
$JSON_PY -c 'import sys; f=open(sys.argv[1], "r+b"); f.seek(100); b=f.read(1)[0]; f.seek(100); f.write(bytes([b ^ 0x5a]))' "$WORK/damaged/$TILE"
"$GPRMAP" verify "$WORK/damaged" >"$WORK/damaged.txt" 2>"$WORK/damaged.err"
rc=$?
check "verify: a damaged tile is a problem naming it, exit 1" "[ $rc -eq 1 ] && grep -q '$TILE: tile file is corrupted' '$WORK/damaged.txt' && grep -q '1 problem(s) found' '$WORK/damaged.err'"
# Two surveys whose run reports the store keeps (no --out: STORE/runs/ID).
"$GPRMAP" run "$WORK/survey" --store "$WORK/pruned" --method truth --complete none --survey-id grid \
  --no-descriptors >/dev/null
"$GPRMAP" run "$WORK/survey_again" --store "$WORK/pruned" --method truth --complete none \
  --survey-id repeat --no-descriptors >/dev/null
[ -d "$WORK/pruned/runs/repeat" ] && [ -d "$WORK/pruned/runs/grid" ] && had_reports=1 || had_reports=0
"$GPRMAP" remove "$WORK/pruned" --survey repeat >"$WORK/remove.txt"
check "remove: the survey and its run report are gone, the other stays" "[ $had_reports = 1 ] && [ ! -e '$WORK/pruned/runs/repeat' ] && [ -d '$WORK/pruned/runs/grid' ] && $JSON_PY -c 'import json,sys; s=json.load(sys.stdin); assert s[\"surveys\"] == [\"grid\"] and s[\"cells_per_class\"][\"pipe\"] == 8' < <('$GPRMAP' query '$WORK/pruned' --json) && '$GPRMAP' verify '$WORK/pruned' >/dev/null"
expect_error "remove: a survey the store does not hold" "no survey 'nope' (the store holds: grid)" \
  remove "$WORK/pruned" --survey nope
"$GPRMAP" run "$WORK/survey_again" --store "$WORK/pruned" --method truth --complete none \
  --survey-id repeat --no-descriptors >/dev/null
exec 9>"$WORK/pruned/.lock" && flock -n 9
expect_error "remove: a store another writer holds is left as it is" "another process is writing" \
  remove "$WORK/pruned" --survey repeat
exec 9>&-
check "remove: the locked store still holds the survey and its report" "[ -d '$WORK/pruned/runs/repeat' ] && '$GPRMAP' query '$WORK/pruned' --json | $JSON_PY -c 'import json,sys; assert sorted(json.load(sys.stdin)[\"surveys\"]) == [\"grid\", \"repeat\"]'"

# A survey is its id and its folder: another folder under the same id is refused, unless asked
# (its data another survey's: one trajectory value differs), or unless it holds the same data.
mkdir -p "$WORK/copy" && cp -r "$WORK/survey" "$WORK/copy/survey"
sed -i '2s/^0,0.000000,0.300000,0.400000,0.025000,/0,0.000000,0.300000,0.400000,0.025001,/' "$WORK/copy/survey/line_000.csv"
check "the copied survey's data differs" "! cmp -s '$WORK/survey/line_000.csv' '$WORK/copy/survey/line_000.csv'"
cp -r "$WORK/store" "$WORK/moved"
"$GPRMAP" run "$WORK/survey_again" --store "$WORK/moved" --method truth --complete none --survey-id grid \
  --no-descriptors >"$WORK/moved.txt" 2>"$WORK/stderr"
check "run: the same data in another folder under its id is the survey moved" "grep -q 'replacing the survey' '$WORK/moved.txt' && grep -q 'survey_again' '$WORK/moved/tileset.json'"
expect_error "run: another survey under a stored survey's id" "another survey under the same id" \
  run "$WORK/copy/survey" --store "$WORK/store" --method truth --complete none --survey-id grid
cp -r "$WORK/other" "$WORK/other_copy"
"$GPRMAP" run "$WORK/copy/survey" --store "$WORK/other_copy" --method truth --complete none \
  --survey-id repeat --replace-survey --no-descriptors >"$WORK/replace.txt"
check "run --replace-survey: the other folder takes the id" 'grep -q "replacing the survey" "$WORK/replace.txt"'
expect_error "merge: the same id from another folder" "another survey under the same id" \
  merge "$WORK/merged" "$WORK/other_copy"
"$GPRMAP" merge "$WORK/merged" "$WORK/other_copy" -o "$WORK/merged_replaced" --replace-survey >"$WORK/mr.txt"
check "merge --replace-survey: the other source takes the id" "grep -q 'replacing the earlier ingest of repeat' '$WORK/mr.txt' && grep -q 'copy/survey' '$WORK/merged_replaced/tileset.json'"
expect_error "run: an existing store's cells are not the ones asked for" "the store has 0.02 m cells, not 0.05 m" \
  run "$WORK/survey" --store "$WORK/store" --method truth --complete none --survey-id grid --voxel-size-m 0.05
"$GPRMAP" run "$WORK/survey" --store "$WORK/with_runs" --method truth --complete none --survey-id third \
  --no-descriptors >/dev/null
"$GPRMAP" merge "$WORK/other" "$WORK/with_runs" -o "$WORK/merged_runs" >/dev/null
check "merge -o keeps the surveys' run reports" '[ -s "$WORK/merged_runs/runs/third/report.json" ]'
ln -s "$WORK/survey" "$WORK/survey_link"
"$GPRMAP" run "$WORK/survey_link/" --store "$WORK/with_runs" --method truth --complete none \
  --survey-id third --no-descriptors --voxel-size-m 0.02 >"$WORK/same.txt"
check "run: the same folder through a link and a slash is the same survey" 'grep -q "replacing the survey" "$WORK/same.txt"'
expect_error "merge: a store with itself" "are the same store: nothing to merge" \
  merge "$WORK/with_runs" "$WORK/with_runs/"
check "merge of a store with itself leaves its run reports" '[ -s "$WORK/with_runs/runs/third/report.json" ]'
# A survey replaced by one without a run report loses the report that described the earlier one.
cp -r "$WORK/with_runs" "$WORK/stale_runs"
mkdir -p "$WORK/elsewhere" && cp -r "$WORK/survey" "$WORK/elsewhere/third"
"$GPRMAP" run "$WORK/elsewhere/third" --store "$WORK/no_report" --method truth --complete none \
  --no-descriptors --voxel-size-m 0.02 --out "$WORK/no_report_run" >/dev/null
rm -rf "$WORK/no_report/runs"
"$GPRMAP" merge "$WORK/stale_runs" "$WORK/no_report" --replace-survey >/dev/null
check "merge --replace-survey: no stale run report of the replaced survey" '[ ! -e "$WORK/stale_runs/runs/third" ] && grep -q "elsewhere/third" "$WORK/stale_runs/tileset.json"'
expect_error "run: --out inside the store's tiles folder" "lies in the store's tiles/ folder" \
  run "$WORK/survey" --store "$WORK/with_runs" --method truth --complete none --survey-id third \
  --no-descriptors --out "$WORK/with_runs/tiles/report"

# --- export ---
"$GPRMAP" export "$WORK/store" --format draco -o "$WORK/drc" >"$WORK/export.txt"
check "export draco: files and index" '[ -f "$WORK/drc/draco_index.json" ] && ls "$WORK/drc/"*.drc >/dev/null && grep -q "raw float32 / Draco" "$WORK/export.txt"'
check "draco_decoder (Debian's draco) decodes the tiles" 'for f in "$WORK/drc/"*.drc; do draco_decoder -i "$f" -o "$WORK/x.ply" >/dev/null || exit 1; done'
"$GPRMAP" export "$WORK/store" --format draco --stream >"$WORK/stream.bin" 2>"$WORK/stream.err"
check "export --stream: framed tiles on stdout" '[ "$(head -c 8 "$WORK/stream.bin")" = "GPRMDRC1" ] && grep -q "streamed" "$WORK/stream.err"'
"$GPRMAP" export "$WORK/store" --format octomap -o "$WORK/octo" >/dev/null
check "export octomap: convert_octree reads the .bt files" 'for f in "$WORK/octo/"*.bt; do convert_octree "$f" "$WORK/x.ot" >/dev/null 2>&1 || exit 1; done'
# GIS vector export of a completed store (the ParNet run's, GPRNet-completed): GDAL's ogrinfo
# reads both files, with as many features as the export reports, the utilities as 3D lines.
"$GPRMAP" export "$WORK/detected" --format gpkg -o "$WORK/objects.gpkg" >"$WORK/gpkg.txt"
"$GPRMAP" export "$WORK/detected" --format geojson -o "$WORK/objects.geojson" >"$WORK/geojson.txt"
LINES=$(sed -n 's/.*: \([0-9]*\) utility line(s), \([0-9]*\) other.*/\1/p' "$WORK/gpkg.txt")
POINTS=$(sed -n 's/.*: \([0-9]*\) utility line(s), \([0-9]*\) other.*/\2/p' "$WORK/gpkg.txt")
check "export gpkg: utility lines found" '[ -n "$LINES" ] && [ "$LINES" -ge 2 ]'
ogrinfo -ro -so "$WORK/objects.gpkg" utility_lines >"$WORK/ogr_lines.txt" 2>&1
ogrinfo -ro -so "$WORK/objects.gpkg" objects >"$WORK/ogr_points.txt" 2>&1
check "ogrinfo reads the GeoPackage: each layer's geometry, count and CRS" 'grep -q "Geometry: 3D Line String" "$WORK/ogr_lines.txt" && grep -q "Feature Count: $LINES\$" "$WORK/ogr_lines.txt" && grep -q "EPSG\",32631" "$WORK/ogr_lines.txt" && grep -q "Geometry: 3D Point" "$WORK/ogr_points.txt" && grep -q "Feature Count: $POINTS\$" "$WORK/ogr_points.txt"'
ogrinfo -ro -so -al "$WORK/objects.geojson" >"$WORK/ogr_geojson.txt" 2>&1
check "ogrinfo reads the GeoJSON: every object, in WGS84" "grep -q \"Feature Count: \$((LINES + POINTS))\" '$WORK/ogr_geojson.txt' && grep -q 'EPSG\",4326' '$WORK/ogr_geojson.txt'"
expect_error "export gpkg: a file not named .gpkg" "a GeoPackage is named .gpkg" export "$WORK/detected" --format gpkg -o "$WORK/objects.json"
check "no file after the refused export" '[ ! -e "$WORK/objects.json" ]'

# 3D Tiles for web viewers: a tileset.json of glTF point tiles, each valid by the Khronos
# glTF-Validator; a tile store's folder (its manifest is also a tileset.json) is never replaced.
"$GPRMAP" export "$WORK/detected" --format 3dtiles -o "$WORK/3dtiles" >"$WORK/3dtiles.txt"
GLBS=$(sed -n 's/.*tileset.json: \([0-9]*\) glTF tile(s).*/\1/p' "$WORK/3dtiles.txt")
check "export 3dtiles: a 3D Tiles 1.1 tileset with a leaf per glTF tile" "$JSON_PY -c '
import json, sys
t = json.load(open(sys.argv[1]))
def leaves(n): return ([n] if \"content\" in n else []) + [l for c in n.get(\"children\", []) for l in leaves(c)]
found = leaves(t[\"root\"])
assert t[\"asset\"][\"version\"] == \"1.1\" and len(found) == int(sys.argv[2]) > 0 and all(x[\"content\"][\"uri\"].endswith(\".glb\") for x in found), t' '$WORK/3dtiles/tileset.json' '$GLBS'"
NODE_PATH="$SRC/.cache/node/node_modules" node "$SRC/tests/export/validate_gltf.js" "$WORK/3dtiles/tiles/"*.glb >"$WORK/gltf_valid.json" 2>&1
check "glTF-Validator: no error or warning in any tile" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert len(r) == int(sys.argv[2]) and all(x[\"errors\"] == 0 and x[\"warnings\"] == 0 for x in r), r' '$WORK/gltf_valid.json' '$GLBS'"
CELLS3D=$(sed -n 's/.*glTF tile(s), \([0-9]*\) point(s).*/\1/p' "$WORK/3dtiles.txt")
node "$SRC/tests/export/cesium_check_tileset.js" "$WORK/3dtiles" "$SRC/.cache/node/node_modules" "$CELLS3D" \
  >"$WORK/cesium.json" 2>"$WORK/cesium.err"
check "CesiumJS in headless Chromium loads and draws every point of the 3D Tiles export" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"ok\"] and r[\"statistics\"][\"numberOfPointsLoaded\"] == int(sys.argv[2]) and r[\"pixelsFromTileset\"] > 0 and not r[\"warnings\"] and abs(r[\"boundingSphere\"][\"lat\"] - 52.0116) < 1e-3, r' '$WORK/cesium.json' '$CELLS3D' || { cat '$WORK/cesium.err' | tail -5; false; }"
expect_error "export 3dtiles: never over a tile store" "no gprmap_3dtiles.json of an earlier output" \
  export "$WORK/detected" --format 3dtiles -o "$WORK/store"
check "the store is still a store" "\"$GPRMAP\" query \"$WORK/store\" >/dev/null"
rm "$WORK/3dtiles/tiles/"*.glb
"$GPRMAP" export "$WORK/detected" --format 3dtiles -o "$WORK/3dtiles" >/dev/null
REEXPORT=$?
check "export 3dtiles: an earlier export is replaced" '[ "$REEXPORT" -eq 0 ] && [ "$(ls "$WORK/3dtiles/tiles/"*.glb | wc -l)" -eq "$GLBS" ]'

# LAS 1.4 of the cells: vis.gl's reader (@loaders.gl/las) reads as many points as were written.
"$GPRMAP" export "$WORK/detected" --format las -o "$WORK/cells.las" >"$WORK/las.txt"
LASPOINTS=$(sed -n 's/.*: \([0-9]*\) point(s), .*LAS 1.4.*/\1/p' "$WORK/las.txt")
node "$SRC/tests/export/read_las.mjs" "$SRC/.cache/node/node_modules" "$WORK/cells.las" >"$WORK/las.json" 2>"$WORK/las.err"
check "export las: a LAS 1.4 file that loaders.gl reads point for point" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"version\"] == \"1.4\" and r[\"points\"] == int(sys.argv[2]) > 0, r' '$WORK/las.json' '$LASPOINTS'"
expect_error "export las: a file not named .las" "a LAS file is named .las" export "$WORK/detected" --format las -o "$WORK/cells.laz"
# A file export replaces only an earlier output of its kind: the store's own manifest, named as a
# GeoJSON target, stays (it was overwritten, and the store lost).
cp "$WORK/detected/tileset.json" "$WORK/tileset_before.json"
expect_error "export geojson: not over the store's manifest" "tileset.json: exists and is not a GeoJSON file; not replaced" export "$WORK/detected" --format geojson -o "$WORK/detected/tileset.json"
check "export geojson: the manifest left as it was" "cmp -s '$WORK/tileset_before.json' '$WORK/detected/tileset.json'"
cp "$WORK/objects.gpkg" "$WORK/objects_gpkg.las"
expect_error "export las: not over a GeoPackage" "objects_gpkg.las: exists and is not a LAS file" export "$WORK/detected" --format las -o "$WORK/objects_gpkg.las"
"$GPRMAP" export "$WORK/detected" --format las -o "$WORK/cells.las" >/dev/null 2>&1
check "export las: an earlier LAS file is replaced" '[ $? -eq 0 ]'
"$GPRMAP" export "$WORK/detected" --format gpkg -o "$WORK/objects.gpkg" >/dev/null 2>&1
check "export gpkg: an earlier GeoPackage is replaced" '[ $? -eq 0 ]'
expect_usage_error "export: no -o" "export: -o: give -o FILE" export "$WORK/detected" --format geojson
expect_usage_error "export: --stream for another format" "export: --stream: is for --format draco" export "$WORK/detected" --format las --stream
expect_usage_error "query: an unknown class" "query: --class: unknown class 'tunnel' (known:" query "$WORK/detected" --class tunnel
expect_usage_error "query: --at without --radius" "query: --at: needs --radius" query "$WORK/detected" --at 593140,5763190,44
expect_error "query: a place in another UTM zone names the option" "--at-wgs84 52.0116,190,45 lies outside store" query "$WORK/detected" --at-wgs84 52.0116,190,45 --radius 5
expect_usage_error "query: --radius without a centre" "query: --radius: needs --at or --at-wgs84" query "$WORK/detected" --class pipe --radius 0.1
expect_usage_error "query: a latitude of 95" "query: --at-wgs84: latitude 95 is not in [-90, 90] degrees" query "$WORK/detected" --at-wgs84 95,4.35,44 --radius 1

# --- localize: a sequence of line 1 against the store's descriptors ---
PRIOR=$($JSON_PY -c "
import math
R = 6378137.0
print(f'{52.0116 + math.degrees(0.6 / R):.9f},{4.3571 + math.degrees(1.5 / (R * math.cos(math.radians(52.0116)))):.9f}')")
"$GPRMAP" localize --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --radius-m 2 \
  --trace 40 --traces 8 --spacing-m 0.02 --time-zero-ns 1.7677 --json >"$WORK/where.json" 2>"$WORK/where.err"
check "localize: line 1 trace 40 found by the sequence" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"record\"] == {\"survey\": \"grid\", \"line\": 1, \"trace\": 40} and r[\"method\"] == \"sequence\" and r[\"score\"] > 0.99 and r[\"alternatives\"][0][\"trace\"] == 40 and r[\"alternatives\"][0][\"score\"] == r[\"score\"] and 1 <= len(r[\"alternatives\"]) <= 5, r' '$WORK/where.json'"
"$GPRMAP" localize --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --radius-m 2 \
  --trace 40 --method single --time-zero-ns 1.7677 --json >"$WORK/single.json" 2>"$WORK/single.err"
check "localize: a single A-scan by its NetVLAD descriptor" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"record\"][\"trace\"] == 40 and r[\"record\"][\"line\"] == 1 and r[\"method\"] == \"single\" and r[\"descriptors\"] == \"netvlad\", r' '$WORK/single.json'"
# The answer stands out: its runner-up (the best match 0.25 m or more away) scores far lower.
for f in where single; do
  check "localize: $f's answer is not doubtful, its runner-up 0.25 m or more away" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); u=r[\"runner_up\"]; assert not r[\"doubtful\"] and u[\"distance_m\"] >= 0.25 and u[\"margin\"] > 0.3 and abs(r[\"score\"] - u[\"score\"] - u[\"margin\"]) < 1e-9, r' '$WORK/$f.json'"
done
check "localize: no doubt, no warning" '! grep -q "doubtful" "$WORK/where.err" "$WORK/single.err"'
# A scan of another scene (two parallel pipes) over the same ground: placed somewhere, but doubtful.
sed 's/"trace_spacing_m": 0.04/"trace_spacing_m": 0.02/; s/"time_window_ns": 14/"time_window_ns": 16/' \
  "$SRC/examples/surveys/two_parallel_pipes_line.json" >"$WORK/foreign_plan.json"
"$GPRMAP" simulate "$SRC/examples/scenes/two_parallel_pipes.json" --plan "$WORK/foreign_plan.json" \
  --mode fast -o "$WORK/foreign" >/dev/null
for traces in 1 8; do
  "$GPRMAP" localize --store "$WORK/store" --scan "$WORK/foreign/line_000.out" --prior "$PRIOR" --radius-m 2 \
    --trace 30 --traces $traces --json >"$WORK/foreign_$traces.json" 2>"$WORK/stderr"
  check "localize: a scan of another scene is doubtful ($traces trace(s))" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); d=r[\"doubt\"]; assert r[\"doubtful\"] and d[\"low_score\"] and r[\"score\"] < d[\"score_below\"], r' '$WORK/foreign_$traces.json' && grep -q 'line_000.out: the position is doubtful: its score' '$WORK/stderr'"
done
# Time zeros 0.07 and 0.06 ns from the map's 1.7678 end the trace's own window another tenth of a
# nanosecond (12.80, 12.60 ns): described in the store's 12.70 ns instead of refused.
for tz in 1.70 1.83; do
  "$GPRMAP" localize --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --radius-m 2 \
    --trace 40 --method single --time-zero-ns $tz --json >"$WORK/tz_$tz.json" 2>"$WORK/stderr"
  check "localize: a time zero of $tz ns is described in the store's window" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"record\"][\"line\"] == 1 and abs(r[\"record\"][\"trace\"] - 40) <= 1, r' '$WORK/tz_$tz.json'"
done
"$GPRMAP" localize --store "$WORK/store" --scan "$WORK/survey/line_002.out" --prior "$PRIOR" --radius-m 3 \
  --trace 10 --method single --json >"$WORK/own_t0.json" 2>"$WORK/stderr"
check "localize: time zero from the fast-mode file itself" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"time_zero_from\"] == \"file\" and abs(r[\"time_zero_ns\"] - 1.7678) < 1e-3 and r[\"record\"][\"line\"] == 2 and r[\"record\"][\"trace\"] == 10, r' '$WORK/own_t0.json'"
# A SEG-Y copy does not carry the file's time zero: inside the survey folder the folder's is
# taken, as run takes it; out of it, the (absent) direct wave's.
"$GPRMAP" convert "$WORK/survey/line_002.out" -o "$WORK/survey/line_002_copy.sgy" >/dev/null 2>&1
"$GPRMAP" localize --store "$WORK/store" --scan "$WORK/survey/line_002_copy.sgy" --prior "$PRIOR" \
  --radius-m 3 --trace 10 --method single --json >"$WORK/folder_t0.json" 2>"$WORK/stderr"
check "localize: time zero from the simulated survey folder, as run takes it" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"time_zero_from\"] == \"survey folder\" and abs(r[\"time_zero_ns\"] - 1.7678) < 1e-3 and r[\"record\"][\"line\"] == 2 and r[\"record\"][\"trace\"] == 10, r' '$WORK/folder_t0.json'"
mv "$WORK/survey/line_002_copy.sgy" "$WORK/lone_line.sgy"
expect_error "localize: a line out of its folder, time zero from its (absent) direct wave" "--time-zero-ns" localize \
  --store "$WORK/store" --scan "$WORK/lone_line.sgy" --prior "$PRIOR" --radius-m 3 --method single
mkdir -p "$WORK/field_folder" && cp "$WORK/lone_line.sgy" "$WORK/field_folder/"
echo '{"hello": 1}' >"$WORK/field_folder/manifest.json"  # another tool's manifest
expect_error "localize: another tool's manifest beside the scan is not a survey folder" "--time-zero-ns" \
  localize --store "$WORK/store" --scan "$WORK/field_folder/lone_line.sgy" --prior "$PRIOR" --radius-m 3 --method single
expect_error "localize: a sequence from a file without a spacing" "bscan_pipe_sand_merged.out: the file states no trace spacing; give --spacing-m" \
  localize --store "$WORK/store" --scan "$REF/gprmax/bscan_pipe_sand_merged.out" --prior "$PRIOR" --traces 4
expect_error "localize: a first trace past the file, however large" "--trace 18446744073709551610 --traces 8 asks for traces beyond the file's" \
  localize --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --trace 18446744073709551610 --traces 8
expect_usage_error "localize: one A-scan's method with a sequence's traces" "--method single matches one A-scan: give --method sequence for 8 traces" \
  localize --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --trace 40 --traces 8 --method single
expect_error "localize: a prior outside the store's UTM zone" "--prior -33.8,151.2 lies outside store" \
  localize --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior -33.8,151.2 --time-zero-ns 1.7677
# The sequence's spacing from the file (its traces' positions: 2 cm), not given.
"$GPRMAP" localize --store "$WORK/merged" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --radius-m 2 \
  --trace 40 --traces 8 --descriptors correlation --time-zero-ns 1.7677 --json >"$WORK/corr.json" 2>"$WORK/stderr"
check "localize --descriptors correlation: the merged store's correlation survey" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"record\"] == {\"survey\": \"repeat\", \"line\": 1, \"trace\": 40} and r[\"descriptors\"] == \"correlation\", r' '$WORK/corr.json'"
expect_error "localize: descriptors the store does not hold" "holds no correlation descriptors" localize \
  --store "$WORK/store" --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --descriptors correlation
expect_usage_error "localize: an impossible trace spacing" "localize: --spacing-m: must be in [1e-05, 100] m, got 1e307" localize --store "$WORK/store" \
  --scan "$WORK/survey/line_001.out" --prior "$PRIOR" --traces 2 --spacing-m 1e307
expect_error "localize: a prior far outside the map" "no descriptor records within" localize --store "$WORK/store" \
  --scan "$WORK/survey/line_001.out" --prior 52.1,4.4 --radius-m 2 --time-zero-ns 1.7677
expect_error "localize: a scan of another time window" "another time window" localize --store "$WORK/store" \
  --scan "$REF/gprmax/bscan_pipe_sand_merged.out" --prior "$PRIOR" --radius-m 2 --traces 4 --spacing-m 0.02
"$GPRMAP" eval localize --soil wet_clay --db 200 --queries 20 --seed 5 --json >"$WORK/eval_loc.json"
# Measured (2026-12-25): recall@1 0.95-1.0 for the four methods here; the floor leaves three of 20
# queries. The paired counts must agree with the recalls: second_only - first_only = the recall
# difference times the queries.
check "eval localize --json: the four methods scored" "$JSON_PY - '$WORK/eval_loc.json' <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
m = r['methods']
assert set(m) == {'netvlad', 'correlation', 'sequence', 'netvlad_sequence'} and r['soil'] == 'wet_clay', r
assert r['queries'] == 20 and r['database'] == 200, r
for name, v in m.items():
    hits = v['recall_at_1'] * 20
    assert abs(hits - round(hits)) < 1e-9 and v['recall_at_1'] >= 0.85, (name, v)
    assert v['recall_at_5'] >= v['recall_at_1'], (name, v)
for pair, c in r['paired'].items():
    a, b = pair.split('_vs_')
    assert round((m[b]['recall_at_1'] - m[a]['recall_at_1']) * 20) == c['second_only'] - c['first_only'], pair
PY"
"$GPRMAP" eval localize --soil dry_sand --db 100 --queries 10 --seeds 5,6 --method correlation --json >"$WORK/pooled.json"
check "eval localize --seeds: two scenes pooled" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); m=r[\"methods\"][\"correlation\"]; s=r[\"scenes\"]; assert r[\"seeds\"] == [5, 6] and len(s) == 2 and abs(m[\"recall_at_1\"] - (s[0][\"methods\"][\"correlation\"][\"recall_at_1\"] + s[1][\"methods\"][\"correlation\"][\"recall_at_1\"]) / 2) < 1e-9' '$WORK/pooled.json'"
expect_usage_error "eval localize --seeds: not integers" "eval localize: --seeds: must be comma-separated integers from 0 to 2^64 - 1, got '5,x'" eval localize --soil dry_sand --seeds 5,x
expect_usage_error "eval localize: unknown soil" "eval localize: --soil: unknown soil 'marble' (known: dry_sand," eval localize --soil marble --db 200 --queries 5

# --- a real line: MALA RD3 from the EGRIP ice core site with its GNSS log (.cor), no trajectory file ---
mkdir -p "$WORK/mala" && cp "$REF/realdata/ImpDAR_MALA/"ten_col.* "$WORK/mala/"
"$GPRMAP" run "$WORK/mala" --store "$WORK/mala_store" --json >"$WORK/mala.json" 2>"$WORK/stderr"
check "run on a real MALA line georeferences it by its GNSS (Greenland: UTM 25N) and describes its traces" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"crs\"] == \"EPSG:32625\" and r[\"lines\"] == 1 and r[\"traces\"] == 10 and r[\"descriptors\"] == 10 and r[\"descriptor_kind\"].startswith(\"netvlad/2 \")' '$WORK/mala.json'"

# --- a real line: Sensors & Software DT1 with its projected GNSS track (GPS.xyz), no trajectory file ---
mkdir -p "$WORK/sns" && cp "$REF/realdata/GPRPy_SnS_ComOffs/"* "$WORK/sns/"
expect_error "run: a projected track needs the store's CRS" \
  "GPS.xyz: positions are projected in a CRS the file does not state; give it (--crs EPSG:326zz" \
  run "$WORK/sns" --store "$WORK/sns_store"
check "run: the refused survey left no store" '[ ! -e "$WORK/sns_store" ]'
"$GPRMAP" run "$WORK/sns" --store "$WORK/sns_store" --crs EPSG:32611 --json >"$WORK/sns.json" 2>"$WORK/stderr"
check "run on a real DT1 line places its traces on the GPS.xyz track (Yosemite Valley: UTM 11N) and describes them" "$JSON_PY -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r[\"crs\"] == \"EPSG:32611\" and r[\"lines\"] == 1 and r[\"traces\"] == 531 and r[\"descriptors\"] == 531, r' '$WORK/sns.json'"
# Trace 265 of 531 (its header positions 2 ft apart) lies half way along the track's 338 m: the
# store's record for it is there, and a sequence from it is placed on it.
"$GPRMAP" localize --store "$WORK/sns_store" --scan "$WORK/sns/XLINE00.DT1" --trace 265 --traces 8 \
  --prior 37.7256,-119.6338 --radius-m 200 --json >"$WORK/sns_localize.json" 2>/dev/null
check "localize: the DT1's trace is found where its GPS.xyz track puts it" "$JSON_PY -c '
import json, math, sys
rows = [[float(v) for v in l.split(\",\")] for l in open(sys.argv[2]) if l.strip()]
along = [0.0]
for a, b in zip(rows, rows[1:]): along.append(along[-1] + math.hypot(b[0] - a[0], b[1] - a[1]))
half = along[-1] / 2
k = max(i for i in range(len(rows) - 1) if along[i] <= half)
w = (half - along[k]) / (along[k + 1] - along[k])
x, y = (rows[k][j] + w * (rows[k + 1][j] - rows[k][j]) for j in range(2))
r = json.load(open(sys.argv[1]))
assert r[\"record\"][\"trace\"] == 265 and not r[\"doubtful\"], r
best = r[\"alternatives\"][0]
assert best[\"trace\"] == 265 and math.hypot(best[\"x_m\"] - x, best[\"y_m\"] - y) < 0.01, (best, x, y)
assert math.hypot(r[\"x_m\"] - x, r[\"y_m\"] - y) < 0.5, (r, x, y)
' '$WORK/sns_localize.json' '$WORK/sns/GPS.xyz'"
# The track's CRS is stated on every run, so that a store in another CRS refuses it.
expect_error "run: a projected track into an existing store still needs --crs" \
  "positions are projected in a CRS the file does not state" run "$WORK/sns" --store "$WORK/sns_store"
expect_error "run: a projected track in another CRS than the store's" "the store is in EPSG:32611, not EPSG:32610" \
  run "$WORK/sns" --store "$WORK/sns_store" --crs EPSG:32610
# The track is part of the survey's data: the same folder with another track is other data.
sed -i '1s/^267918.654/267919.654/' "$WORK/sns/GPS.xyz"
expect_error "run: a changed GPS.xyz is other data under the same id" "holds other data than when it was ingested as survey 'sns'" \
  run "$WORK/sns" --store "$WORK/sns_store" --crs EPSG:32611
# Beside a second DT1 line the track could be either's: run says why it places neither.
cp "$WORK/sns/XLINE00.DT1" "$WORK/sns/XLINE01.DT1" && cp "$WORK/sns/XLINE00.HD" "$WORK/sns/XLINE01.HD"
expect_error "run: GPS.xyz beside two DT1 lines is not used, and run says so" \
  "is not used, the folder holding other DT1 lines too (give the line its own XLINE00.csv)" \
  run "$WORK/sns" --store "$WORK/sns_store2" --crs EPSG:32611

# --- eval map: the whole job scored against the survey's dense truth ---
"$GPRMAP" eval map --data "$WORK/survey" --method truth --complete none,primitives \
  --work "$WORK/eval_map" --json >"$WORK/eval_map.json" 2>/dev/null
check "eval map exits 0" '[ $? -eq 0 ]'
# The oracle's apexes lie on the three objects' tops (each cell within 5 cm of a surface), every
# object is found with its class, and the primitives cover more of the surfaces than apexes do.
check "eval map: every object found with its class, apexes on the surfaces" "$JSON_PY -c '
import json,sys
j=json.load(open(sys.argv[1])); n=j[\"methods\"][\"none\"]; p=j[\"methods\"][\"primitives\"]
assert j[\"surveys\"] == [\"survey\"] and j[\"threshold_m\"] == 0.05
assert n[\"objects\"] == 3 and n[\"seen\"] == 3 and n[\"found\"] == 3 and n[\"found_with_class\"] == 3, n
assert n[\"precision\"] > 0.95 and n[\"cells\"] == 12 and n[\"miou\"] == 1.0 and n[\"empty_maps\"] == 0, n
assert p[\"recall\"] > 2 * n[\"recall\"] and p[\"gt_pred\"] < n[\"gt_pred\"], (p, n)
assert n[\"by_class\"][\"pipe\"] == {\"objects\": 2, \"found\": 2, \"mapped_as\": {\"pipe\": 2}}
assert len(n[\"per_survey\"]) == 1 and n[\"per_survey\"][0][\"survey\"] == \"survey\"
' '$WORK/eval_map.json'"
check "eval map removes the stores it made" '[ -d "$WORK/eval_map" ] && [ -z "$(ls -A "$WORK/eval_map")" ]'
mkdir -p "$WORK/tmp"
TMPDIR="$WORK/tmp" "$GPRMAP" eval map --data "$WORK/survey" --method truth --complete none >"$WORK/eval_map.txt" 2>/dev/null
check "eval map leaves no temporary folder" '[ -z "$(ls -A "$WORK/tmp")" ]' 
check "eval map prints a table and the classes" 'grep -q "^none .* 3/3 .* 3/3 .* 3/3" "$WORK/eval_map.txt" && grep -q "pipe   2/2: pipe 2" "$WORK/eval_map.txt"'
expect_error "eval map: no such data" "nowhere" eval map --data "$WORK/nowhere"
expect_usage_error "eval map: a completion twice" "eval map: --complete: 'none' given twice" eval map --data "$WORK/survey" --complete none,none
expect_usage_error "eval map: an unknown completion" "eval map: --complete: 'pcn' is not gprnet, primitives or none" eval map --data "$WORK/survey" --complete gprnet,pcn
cp -r "$WORK/survey" "$WORK/no_truth"
rm "$WORK/no_truth/objects_dense.ply"
expect_error "eval map: a survey without dense truth" "objects_dense.ply" eval map --data "$WORK/no_truth" --method truth --complete none

# --- bad input: one error line, the store unchanged ---
cp "$WORK/store/tileset.json" "$WORK/manifest.before"
mkdir -p "$WORK/empty"
expect_error "run: a survey with no lines" "has no lines" run "$WORK/empty" --store "$WORK/store"
cp -r "$WORK/survey" "$WORK/cut"
head -20 "$WORK/survey/line_002.csv" >"$WORK/cut/line_002.csv"
expect_error "run: a trajectory shorter than the line" "shorter than the line" run "$WORK/cut" --store "$WORK/store"
$JSON_PY - "$WORK/survey/line_001.csv" "$WORK/cut/line_001.csv" <<'PY'
import sys
rows = open(sys.argv[1]).read().splitlines()
rows[5], rows[6] = rows[6], rows[5]
open(sys.argv[2], 'w').write('\n'.join(rows) + '\n')
PY
cp "$WORK/survey/line_002.csv" "$WORK/cut/line_002.csv"
expect_error "run: trajectory out of order" "out of order" run "$WORK/cut" --store "$WORK/store"
cp -r "$WORK/survey" "$WORK/inconsistent"
$JSON_PY -c 'import json,sys; p=sys.argv[1]; m=json.load(open(p)); m["lines"][1]["traces"]=500; json.dump(m,open(p,"w"))' "$WORK/inconsistent/manifest.json"
expect_error "run: a line with other traces than its manifest lists" "line_001.out: 131 traces, but the survey's manifest.json lists 500" run "$WORK/inconsistent" --store "$WORK/store"
cp "$WORK/survey/manifest.json" "$WORK/inconsistent/manifest.json"
$JSON_PY -c 'import json,sys; p=sys.argv[1]; m=json.load(open(p)); m["lines"][1]["id"]=0; json.dump(m,open(p,"w"))' "$WORK/inconsistent/manifest.json"
expect_error "run: two lines with one id" "manifest.json: two lines have the id 0" run "$WORK/inconsistent" --store "$WORK/store"
# The report folder is made after the store's commit: one that cannot be made fails the run first.
touch "$WORK/a_file"
expect_error "run: a report folder that cannot be made" "a_file/run: cannot create folder: '$WORK/a_file' is not a folder" run "$WORK/survey" --store "$WORK/store" --survey-id grid --method truth --complete none --out "$WORK/a_file/run"
check "the store is unchanged after the failed runs" 'cmp -s "$WORK/store/tileset.json" "$WORK/manifest.before"'
expect_error "run: a new store in an impossible CRS" "not a WGS84 / UTM code" run "$WORK/survey" --store "$WORK/s2" --crs EPSG:4326
cp -r "$WORK/store" "$WORK/broken"
printf '{"format": "gprmap tile store",' >"$WORK/broken/tileset.json"
expect_error "query: malformed manifest" "tileset.json" query "$WORK/broken"
cp -r "$WORK/store" "$WORK/corrupt"
for f in "$WORK/corrupt/tiles/"*.vdb; do printf 'XXXX' | dd of="$f" bs=1 seek=300 conv=notrunc 2>/dev/null; done
expect_error "export: corrupted tile" "corrupted" export "$WORK/corrupt" --format draco -o "$WORK/drc2"
check "no export folder after the failure" '[ ! -e "$WORK/drc2" ]'
expect_error "merge -o: a corrupted tile" "corrupted" merge "$WORK/store" "$WORK/corrupt" -o "$WORK/merged_bad"
check "no new store after the failed merge" '[ ! -e "$WORK/merged_bad" ]'
mkdir -p "$WORK/photos" && touch "$WORK/photos/holiday.jpg"
expect_error "export into a folder holding other files" "holds other files" export "$WORK/store" --format draco -o "$WORK/photos"
check "the folder is left as it was" '[ "$(ls -A "$WORK/photos")" = holiday.jpg ]'
expect_error "run: a survey id that is a path" "not a plain name" run "$WORK/survey" --store "$WORK/s_id" --method truth --complete none --survey-id ../../evil
check "no store after the refused id" '[ ! -e "$WORK/s_id" ] && [ ! -e "$WORK/evil" ]'
expect_usage_error "query: nan in a box" "not a finite number" query "$WORK/store" --box nan,0,0,1,1,1
expect_usage_error "query: two places at once" "excludes" query "$WORK/store" --box 0,0,0,1,1,1 --at 0,0,0 --radius 1
CENTRE=$("$GPRMAP" query "$WORK/store" --class pipe --json | $JSON_PY -c 'import json,sys; p=json.load(sys.stdin)[0]["position_m"]; print(",".join(f"{v:.3f}" for v in p))')
"$GPRMAP" query "$WORK/store" --at "$CENTRE" --radius 1e9 >"$WORK/far.txt"
check "query: a radius of 1e9 m finds every cell" 'grep -q "^12 cell(s)" "$WORK/far.txt"'
BOX=$(echo "$CENTRE" | $JSON_PY -c 'import sys; x,y,z=map(float,sys.stdin.read().split(",")); print(f"{x+50},{y+50},{z+5},{x-50},{y-50},{z-5}")')
"$GPRMAP" query "$WORK/store" --box "$BOX" >"$WORK/inverted.txt"
check "query: a box given by its corners in any order" 'grep -q "^12 cell(s)" "$WORK/inverted.txt"'

expect_usage_error "localize: a trace before the first" "--trace" localize --store "$WORK/store" --scan "$WORK/survey/line_000.out" --prior 52.0116,4.3571 --trace -1
expect_usage_error "localize: a prior with trailing text" "must be LAT,LON" localize --store "$WORK/store" --scan "$WORK/survey/line_000.out" --prior 52,4x
expect_usage_error "localize: a prior off the globe" "latitude within" localize --store "$WORK/store" --scan "$WORK/survey/line_000.out" --prior 91,4

# --- interruption: Ctrl-C ends with 130 and leaves no output ---
"$GPRMAP" dataset make --scenes 40 --seed 5 --mode fast --lines 2 -o "$WORK/interrupted" >/dev/null 2>"$WORK/int.err" &
PID=$!
for _ in $(seq 1 200); do ls -A "$WORK" | grep -q '^\.interrupted\.partial-' && break; sleep 0.1; done
sleep 1
kill -INT "$PID"
wait "$PID"
RC=$?
check "dataset make: Ctrl-C exits 130" '[ "$RC" -eq 130 ] && grep -q "interrupted" "$WORK/int.err"'
check "dataset make: nothing left after Ctrl-C" '! ls -A "$WORK" | grep -q "interrupted"'
"$GPRMAP" run "$WORK/survey" --store "$WORK/s3" --method truth --complete none --crs EPSG:32632 --out "$WORK/run3" >/dev/null
expect_error "merge: stores in different CRS" "cannot be merged" merge "$WORK/store" "$WORK/s3"
expect_error "query: no store" "no tile store here" query "$WORK/nowhere"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
