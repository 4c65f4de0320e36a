#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz/ and runs each for SECONDS (default 180),
# seeded with the reference files. Prints executions and crashes per target; crash inputs are
# kept in build-fuzz/crashes/<target>/.
# usage: tools/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
B="$ROOT/build-fuzz"
SECONDS_EACH="${1:-180}"
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(dzt dt1 mala segy gprmax)
REF="$ROOT/../shared/reference"

"$ROOT/tools/install_deps.sh"
if [ ! -f "$B/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DGPRMAP_BUILD_FUZZERS=ON -DGPRMAP_BUILD_TESTS=OFF
fi
cmake --build "$B" -j "$(nproc)" --target $(printf 'fuzz_%s ' "${TARGETS[@]}")

seed() {  # seed TARGET: a corpus folder with the matching real files
  local c="$B/corpus/$1"
  mkdir -p "$c"
  case "$1" in
    dzt) cp "$REF/realdata/GPRPy_GSSI/FILE____032.DZT" "$c/real" ;;
    dt1) { cat "$REF/realdata/GPRPy_SnS_ComOffs/XLINE00.HD"; printf '\0'; head -c 31280 "$REF/realdata/GPRPy_SnS_ComOffs/XLINE00.DT1"; } >"$c/real"
         sed -i '0,/NUMBER OF TRACES   = 531/s//NUMBER OF TRACES   = 10 /' "$c/real" ;;
    mala) { cat "$REF/realdata/ImpDAR_MALA/ten_col.rad"; printf '\0'; cat "$REF/realdata/ImpDAR_MALA/ten_col.rd3"; } >"$c/real" ;;
    segy) "$ROOT/build/gprmap" convert "$REF/realdata/ImpDAR_MALA/ten_col.rd3" -o "$c/real.sgy" >/dev/null 2>&1 || true ;;
    gprmax) cp "$REF/gprmax/ascan_pipe_sand.out" "$c/real" ;;
  esac
  echo "$c"
}

for t in "${TARGETS[@]}"; do
  corpus="$(seed "$t")"
  mkdir -p "$B/crashes/$t"
  log="$B/fuzz_$t.log"
  ASAN_OPTIONS=detect_leaks=0 "$B/tests/fuzz/fuzz_$t" "$corpus" -max_total_time="$SECONDS_EACH" \
    -max_len=262144 -rss_limit_mb=4096 -timeout=30 -artifact_prefix="$B/crashes/$t/" -print_final_stats=1 \
    >"$log" 2>&1 || true
  execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
  crashes=$(ls "$B/crashes/$t" | wc -l)
  echo "fuzz_$t: ${execs:-?} executions in ${SECONDS_EACH} s, $crashes crash input(s)"
done
