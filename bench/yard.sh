#!/usr/bin/env bash
# The site-sized macro benchmark: maps the built-in `yard` (a 99 × 64 m plant, 40 m high) at 5 cm from
# a ring of simulated scans (`vantage survey`), batch-scores 10 000 candidates on it (`vantage score`),
# and reports each stage's wall time and peak memory (the maximum resident set size /usr/bin/time -v
# measures). In the same run it scores as many candidates on bench_scoring's building map (the `hall`
# mapped by 10 sweeps from the ellipse 4 m round it, the bytes bench_scoring builds), so the per-ray
# costs compare at equal ray counts; the scoring runs alternate, `--repeat` times.
#
#   bench/yard.sh [--build DIR] [--out DIR] [--scans N] [--candidates N] [--repeat N] [--threads N]
#                 [--max-range M]
#
# Defaults: build/release (VANTAGE_BUILD_DIR), results/bench-yard, 16 scans on the ring 5 m round the
# object's box, 10 000 candidates, 2 repeats, all threads, insertion range 20 m (map.max_range, the
# candidates' ray length; with no limit the site's map holds 2.6 times the leaves and takes over 8 GB,
# bench/README.md). Needs a Release build with the Python package (the candidates stand on the scenes'
# ground) and /usr/bin/time (Debian's `time`). Takes about 40 minutes on 2 busy cores.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${VANTAGE_BUILD_DIR:-$ROOT/build/release}"
OUT="$ROOT/results/bench-yard"
SCANS=16
CANDIDATES=10000
REPEAT=2
THREADS=0
MAX_RANGE=20
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="$2" ;;
    --out) OUT="$2" ;;
    --scans) SCANS="$2" ;;
    --candidates) CANDIDATES="$2" ;;
    --repeat) REPEAT="$2" ;;
    --threads) THREADS="$2" ;;
    --max-range) MAX_RANGE="$2" ;;
    *) echo "bench/yard.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
  shift 2
done
VANTAGE="$BUILD/cli/vantage"
for f in "$VANTAGE" /usr/bin/time; do
  [ -x "$f" ] || { echo "bench/yard.sh: $f not found (build Release first; apt-get install time)" >&2; exit 2; }
done
[ -f "$BUILD/python/vantage/__init__.py" ] ||
  { echo "bench/yard.sh: no Python package in $BUILD/python (VANTAGE_BUILD_PYTHON)" >&2; exit 2; }
workload() { PYTHONPATH="$BUILD/python" /usr/bin/python3 "$ROOT/bench/yard_workload.py" "$@"; }
mkdir -p "$OUT"
SUMMARY="$OUT/summary.tsv"
printf 'stage\twall_s\tpeak_rss_MiB\tdetail\n' >"$SUMMARY"

# run NAME COMMAND...: runs it under /usr/bin/time -v, its stdout to NAME.out; appends a summary row.
run() {
  local name="$1"
  shift
  /usr/bin/time -v -o "$OUT/$name.time" "$@" >"$OUT/$name.out"
  local rss wall
  rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$OUT/$name.time")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; printf "%.1f", s}' "$OUT/$name.time")
  printf '%s\t%s\t%s\t%s\n' "$name" "$wall" "$rss" "${DETAIL:-}" >>"$SUMMARY"
  printf '%-12s %8.1f s %7d MiB  %s\n' "$name" "$wall" "$rss" "${DETAIL:-}"
}

# Maps. The yard: the mission's map update (void rays clear 20 m) with insertion limited to
# MAX_RANGE; the hall: bench_scoring's (unlimited range); neither clears the robot's own volume, as
# bench_scoring does not. Written as .bt (maximum likelihood, pruned), and the hall also as .ot: the
# log-odds tree bench_scoring scores.
printf 'map:\n  max_range: %s\n  clear_robot_volume: false\n' "$MAX_RANGE" >"$OUT/yard.yaml"
printf 'map:\n  clear_robot_volume: false\n' >"$OUT/hall.yaml"
mapfile -t YARD_POSES < <(workload poses yard "$SCANS" 5)
mapfile -t HALL_POSES < <(workload poses hall 10)
echo "==> mapping (vantage survey, 5 cm)"
DETAIL="$SCANS scans, map.max_range $MAX_RANGE m" run survey-yard \
  "$VANTAGE" survey --scene yard "${YARD_POSES[@]}" --config "$OUT/yard.yaml" --threads "$THREADS" \
  --out "$OUT/yard.bt"
DETAIL="10 scans" run survey-hall "$VANTAGE" survey --scene hall "${HALL_POSES[@]}" --config "$OUT/hall.yaml" \
  --threads "$THREADS" --out "$OUT/hall.ot"
DETAIL="10 scans" run survey-hallbt "$VANTAGE" survey --scene hall "${HALL_POSES[@]}" --config "$OUT/hall.yaml" \
  --threads "$THREADS" --out "$OUT/hall.bt"

workload candidates yard "$CANDIDATES" "$OUT/yard.csv"
workload candidates hall "$CANDIDATES" "$OUT/hall.csv"
YARD_ROI="$(workload roi yard)"
HALL_ROI="$(workload roi hall)"

echo "==> scoring $CANDIDATES candidates a map (vantage score, default model, OA), $REPEAT times"
for k in $(seq 1 "$REPEAT"); do
  for m in hall.ot hall.bt yard.bt; do
    scene="${m%%.*}"
    roi="$HALL_ROI"
    [ "$scene" = yard ] && roi="$YARD_ROI"
    name="score-${m/./}-$k"
    DETAIL="" run "$name" "$VANTAGE" score --map "$OUT/$m" --candidates "$OUT/$scene.csv" --roi="$roi" \
      --threads "$THREADS" --out "$OUT/$name.csv" --stats "$OUT/$name.json"
  done
done

# Per-ray cost: the scoring's own time (from --stats: the map's load and the scene's build left out) over
# its rays, wall and CPU (all threads; on a shared machine the wall time moves with the other jobs).
/usr/bin/python3 - "$OUT" "$REPEAT" <<'EOF'
import json, statistics, sys
out, repeat = sys.argv[1], int(sys.argv[2])
maps = ("hallot", "hallbt", "yardbt")
print("\nper map and run: leaves loaded, kernel and its scene, load s, build s, score s, rays, voxels/ray, ns/ray wall, CPU")
ratios = {("wall", "hallot"): [], ("wall", "hallbt"): [], ("cpu", "hallot"): [], ("cpu", "hallbt"): []}
for k in range(1, repeat + 1):
    ns = {}
    for m in maps:
        with open(f"{out}/score-{m}-{k}.json") as f:
            j = json.load(f)
        s = j["score"]
        ns[m] = {"wall": s["ns_per_ray"], "cpu": s["cpu_ns_per_ray"]}
        sc = j["scene"]
        scene = (f"grid of {sc['bricks']} bricks ({sc['mixed_bricks']} mixed, {sc['grid_bytes'] / 2**20:.0f} MiB)"
                 if sc.get("kernel") == "grid" else f"{sc['boxes']} boxes")
        print(f"  {m} run {k}: {j['map']['leaves']} leaves, {scene}, "
              f"{j['map']['load_seconds']:.1f} s, {j['scene']['build_seconds']:.1f} s, {s['seconds']:.1f} s, "
              f"{s['rays']} rays, {s['voxels_per_ray']:.1f} voxels/ray, {s['ns_per_ray']:.0f} ns/ray wall, "
              f"{s['cpu_ns_per_ray']:.0f} CPU")
    for (clock, hall), values in ratios.items():
        values.append(ns["yardbt"][clock] / ns[hall][clock])
print("\nper-ray cost, yard.bt over the hall, each run (median):")
with open(f"{out}/ratios.tsv", "w") as f:
    f.write("clock\tagainst\t" + "\t".join(f"run{k}" for k in range(1, repeat + 1)) + "\tmedian\n")
    for (clock, hall), values in ratios.items():
        med = statistics.median(values)
        print(f"  {clock:4s} / {hall}: " + ", ".join(f"{v:.2f}x" for v in values) + f" ({med:.2f}x)")
        f.write(f"{clock}\t{hall}\t" + "\t".join(f"{v:.3f}" for v in values) + f"\t{med:.3f}\n")
EOF
echo
column -t -s $'\t' "$SUMMARY"
