#!/usr/bin/env bash
# Large maps: what `vantage score` waits for before its first ray. Maps the built-in `yard` (a
# 99 × 64 m plant, 40 m high) at 5 cm from two scans at opposite corners of the site (`vantage
# survey`, written as .bt and .ot), then runs bench_mapping's map benchmarks on them, in one run and
# with the same repetitions: OctoMap's reader against OccupancyMap::load on 1 and 2 threads, and
# OctoMap's reader plus the grid's pour from the tree against MapFile::open plus the pour from the
# file's bytes. Last, `vantage score` of 150 candidates on each map under /usr/bin/time -v, for its
# peak memory and its --stats (load and build seconds).
#
#   bench/map_load.sh [--build DIR] [--out DIR] [--repeat N] [--threads N]
#
# Defaults: build/release (VANTAGE_BUILD_DIR), results/bench-map-load, 5 repetitions (medians
# reported), all threads for the survey and the scoring. Needs a Release build with the Python
# package (the candidates stand on the yard's ground) and /usr/bin/time (Debian's `time`).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${VANTAGE_BUILD_DIR:-$ROOT/build/release}"
OUT="$ROOT/results/bench-map-load"
REPEAT=5
THREADS=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="$2" ;;
    --out) OUT="$2" ;;
    --repeat) REPEAT="$2" ;;
    --threads) THREADS="$2" ;;
    *) echo "bench/map_load.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
  shift 2
done
VANTAGE="$BUILD/cli/vantage"
BENCH="$BUILD/bench/bench_mapping"
for f in "$VANTAGE" "$BENCH" /usr/bin/time; do
  [ -x "$f" ] || { echo "bench/map_load.sh: $f not found (build Release first; apt-get install time)" >&2; exit 2; }
done
[ -f "$BUILD/python/vantage/__init__.py" ] ||
  { echo "bench/map_load.sh: no Python package in $BUILD/python (VANTAGE_BUILD_PYTHON)" >&2; exit 2; }
workload() { PYTHONPATH="$BUILD/python" /usr/bin/python3 "$ROOT/bench/yard_workload.py" "$@"; }
mkdir -p "$OUT"

# Two scans at opposite corners of the object's box, each facing the site's centre.
POSES=(--pose -52,-34,0.58 --pose 52,35,-2.55)
for ext in bt ot; do
  if [ ! -f "$OUT/yard2.$ext" ]; then
    echo "==> mapping the yard from two corners (vantage survey) -> yard2.$ext"
    "$VANTAGE" survey --scene yard "${POSES[@]}" --threads "$THREADS" --out "$OUT/yard2.$ext"
  fi
done

echo "==> the readers and the grid's pour, $REPEAT repetitions (bench_mapping)"
VANTAGE_BENCH_MAPS="$OUT/yard2.bt:$OUT/yard2.ot" "$BENCH" --benchmark_filter='Map/|GridBuild/' \
  --benchmark_repetitions="$REPEAT" --benchmark_report_aggregates_only=true \
  --benchmark_out="$OUT/bench_mapping.json" --benchmark_out_format=json | grep -E 'median|Run on|Load'

echo "==> vantage score of 150 candidates (peak memory, load and build seconds)"
workload candidates yard 150 "$OUT/yard.csv"
for ext in bt ot; do
  /usr/bin/time -v -o "$OUT/score-$ext.time" "$VANTAGE" score --map "$OUT/yard2.$ext" --candidates "$OUT/yard.csv" \
    --threads "$THREADS" --out "$OUT/score-$ext.csv" --stats "$OUT/score-$ext.json" >/dev/null
  rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$OUT/score-$ext.time")
  /usr/bin/python3 - "$OUT/score-$ext.json" "$ext" "$rss" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"  yard2.{sys.argv[2]}: {j['map']['leaves']} leaves, load {j['map']['load_seconds']:.2f} s, "
      f"build {j['scene']['build_seconds']:.2f} s, score {j['score']['seconds']:.2f} s, peak {sys.argv[3]} MiB")
PY
done
