#!/usr/bin/env bash
# Developer entry points. Every verb first installs missing packages, configures and builds
# build/ (Release, ccache when present), then:
#   demo   run the main job on the bundled example and write its outputs under out/demo/
#   test   run every test through CTest
#   bench  run the Google Benchmark programs
#   build  only build
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$ROOT/build"
JOBS="$(nproc)"

setup() {
  "$ROOT/tools/install_deps.sh"
  local launcher=()
  if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
  fi
  cmake --build "$BUILD" -j "$JOBS"
}

demo() {
  local out="$ROOT/out/demo"
  local model="$ROOT/examples/models/street_crossing.in"
  mkdir -p "$out"
  "$BUILD/gprmap" simulate "$model" -o "$out/bscan.out" -n 45 --png "$out/bscan.png"
  # Time zero, background removal and Kirchhoff migration at the dry sand's velocity (eps_r 4).
  "$BUILD/gprmap" plot "$out/bscan.out" --chain "$ROOT/examples/chains/demo_migration.json" \
    --velocity 0.15 --title "street crossing, migrated" -o "$out/bscan_migrated.png"
  # A survey of the 3D street-crossing scene (four lines across the pipes, fast mode), the first
  # line drawn with its ground truth.
  "$BUILD/gprmap" simulate "$ROOT/examples/scenes/street_crossing.json" \
    --plan "$ROOT/examples/surveys/street_crossing_grid.json" --mode fast -o "$out/survey"
  "$BUILD/gprmap" plot "$out/survey/line_000.out" --truth "$out/survey/line_000_truth.json" \
    --title "street crossing survey, ground truth" -o "$out/survey_line_000.png"
  # Hyperbolas of the B-scan, fitted for position, depth and velocity (antennas 5 mm above the
  # ground in the .in file), by the shipped ParNet (models/parnet.md).
  "$BUILD/gprmap" detect "$out/bscan.out" --method parnet --antenna-height-m 0.005 \
    --overlay "$out/bscan_detect.png" | tee "$out/bscan_detect.txt"
  # The main job: every line detected, georeferenced (EPSG:32631 from the plan's anchor in Delft)
  # and fused into the local tile store; then the store as Draco tiles and OctoMap trees, and its
  # objects for a GIS (utility lines and points: GeoJSON in WGS84, a GeoPackage in EPSG:32631).
  "$BUILD/gprmap" run "$out/survey" --store "$out/store" --survey-id street_crossing \
    --out "$out/run" | tee "$out/run.txt"
  "$BUILD/gprmap" export "$out/store" --format draco -o "$out/export/draco"
  "$BUILD/gprmap" export "$out/store" --format octomap -o "$out/export/octomap"
  "$BUILD/gprmap" export "$out/store" --format 3dtiles -o "$out/export/3dtiles"
  "$BUILD/gprmap" export "$out/store" --format las -o "$out/export/cells.las"
  "$BUILD/gprmap" export "$out/store" --format geojson -o "$out/export/objects.geojson"
  "$BUILD/gprmap" export "$out/store" --format gpkg -o "$out/export/objects.gpkg"
  "$BUILD/gprmap" query "$out/store"
  # Where was a scan taken? Eight traces of line 1 matched against the store's NetVLAD descriptors
  # from a prior 1.5 m east and 0.6 m north of the scene's origin (2 m radius); time zero from the
  # survey folder, as the run took it.
  "$BUILD/gprmap" localize --store "$out/store" --scan "$out/survey/line_001.out" \
    --prior 52.011605390,4.357121892 --radius-m 2 --trace 40 --traces 8 \
    | tee "$out/localize.txt"
  echo
  echo "Demo finished. Outputs:"
  echo "  $out/bscan.out           B-scan in gprMax's merged HDF5 layout (/rxs/rx1/Ez: iterations x traces)"
  echo "  $out/bscan.png           picture of the B-scan"
  echo "  $out/bscan_migrated.png  the same after time zero, background removal and migration"
  echo "  $out/survey/             a simulated four-line survey of examples/scenes/street_crossing.json"
  echo "  $out/survey_line_000.png its first line with the ground-truth hyperbolas drawn on it"
  echo "  $out/bscan_detect.png    the hyperbolas found in the B-scan, with depths (bscan_detect.txt)"
  echo "  $out/store/              the tile store (tileset.json + OpenVDB tiles; tiles/README.md)"
  echo "  $out/run/                the run's report.json and sparse.ply (the georeferenced apexes)"
  echo "  $out/localize.txt        where eight traces of line 1 were taken, found in the store"
  echo "  $out/export/draco/       Draco point tiles + draco_index.json"
  echo "  $out/export/octomap/     OctoMap .bt trees + octomap_index.json"
  echo "  $out/export/3dtiles/     3D Tiles 1.1 for web viewers: tileset.json + glTF point tiles"
  echo "  $out/export/cells.las    the cells as a LAS 1.4 point cloud (EPSG:32631)"
  echo "  $out/export/objects.*    the mapped objects for a GIS: .geojson (WGS84), .gpkg (EPSG:32631)"
}

run_tests() {
  ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS"
}

bench() {
  "$BUILD/tests/benchmarks/bench_fdtd" --benchmark_counters_tabular=true "$@"
  "$BUILD/tests/benchmarks/bench_io_proc" --benchmark_counters_tabular=true "$@"
  "$BUILD/tests/benchmarks/bench_survey" --benchmark_counters_tabular=true "$@"
  "$BUILD/tests/benchmarks/bench_detect" --benchmark_counters_tabular=true "$@"
  "$BUILD/tests/benchmarks/bench_tiles" --benchmark_counters_tabular=true "$@"
  "$BUILD/tests/benchmarks/bench_objects" --benchmark_counters_tabular=true "$@"
  OMP_NUM_THREADS=1 "$BUILD/tests/benchmarks/bench_localize" --benchmark_counters_tabular=true "$@"
  "$BUILD/tests/benchmarks/bench_complete" --benchmark_counters_tabular=true "$@"
}

verb="${1:-}"
shift || true
case "$verb" in
  demo) setup; demo ;;
  test) setup; run_tests ;;
  bench) setup; bench "$@" ;;
  build) setup ;;
  *)
    echo "usage: tools/dev.sh demo|test|bench|build" >&2
    exit 2
    ;;
esac
