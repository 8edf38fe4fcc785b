#!/usr/bin/env bash
# Renders docs/performance.png: samples/s against depth for fdtess, OpenSubdiv Bfr and Far, and
# CGAL's Catmull-Clark (bench/tessellate), and fdtess's peak RSS against depth (bench/rss.sh).
#
#   bench/plot.sh [--repetitions N] [--bench-json FILE] [--rss-data FILE]
#
# Builds build-bench/ (Release, FDTESS_BUILD_BENCH=ON), runs bench/tessellate with N
# repetitions (default 3, interleaved at random, medians kept) and bench/rss.sh, writes the
# medians to docs/performance.dat and draws the plot with gnuplot (bench/setup installs it).
# --bench-json and --rss-data reuse the output of earlier runs instead of measuring again.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-bench"
reps=3
bench_json=""
rss_data=""
while (($#)); do
  case "$1" in
    --repetitions) reps="$2"; shift 2 ;;
    --bench-json) bench_json="$2"; shift 2 ;;
    --rss-data) rss_data="$2"; shift 2 ;;
    *) echo "Error: unknown argument '$1'" >&2; sed -n '5p' "$0" >&2; exit 2 ;;
  esac
done
command -v gnuplot >/dev/null || { echo "Error: gnuplot is needed (bench/setup)" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
if [ -z "$bench_json" ] || [ -z "$rss_data" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFDTESS_BUILD_BENCH=ON >/dev/null
  cmake --build "$build" -j2 --target fdtess tessellate >/dev/null
fi
if [ -z "$bench_json" ]; then
  bench_json="$tmp/tessellate.json"
  "$build/bench/tessellate" --benchmark_min_time=0.2 --benchmark_repetitions="$reps" \
    --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true \
    --benchmark_out="$bench_json" --benchmark_out_format=json >&2
fi
if [ -z "$rss_data" ]; then
  rss_data="$tmp/rss.dat"
  "$root/bench/rss.sh" --fdtess "$build/fdtess" --out "$rss_data" >&2
fi

# Medians of samples/s, one block per mesh (gnuplot index 0: torus, 1: mixed); a method not
# run at a depth (Far at depth 8, over its memory cap) is left out of its line.
dat="$root/docs/performance.dat"
python3 - "$bench_json" >"$dat" <<'PY'
import json, sys
# With one repetition there are no aggregates: the single run is its own median.
benchmarks = json.load(open(sys.argv[1]))["benchmarks"]
kind = "median" if any(b.get("aggregate_name") == "median" for b in benchmarks) else None
rows = {}
for b in benchmarks:
    if b.get("aggregate_name") != kind or b.get("error_occurred"):
        continue
    method, mesh, depth = b["run_name"].split("/")[:3]
    rows.setdefault(mesh, {}).setdefault(int(depth.split(":")[1]), {})[method] = b["items_per_second"] / 1e6
methods = ["Fdtess", "Bfr", "FarFull", "FarPrimvar", "Cgal"]
print("# medians of bench/tessellate: M samples/s; '-' = not run")
for mesh in ["torus", "mixed"]:
    print(f"# {mesh}\n# depth " + " ".join(methods))
    for d in sorted(rows.get(mesh, {})):
        r = rows[mesh][d]
        print(d, " ".join(f"{r[m]:.3f}" if m in r else "-" for m in methods))
    print("\n")
PY
# RSS rows: blocks per mesh as well (index 2: 200k faces, 3: 2.4k faces).
awk -v t="$tmp" '!/^#/ && $2 >= 0 {print > (t "/rss.g" $1)}' "$rss_data"
for g in 183 20; do
  echo "# rss, cube-sphere --grid $g: depth peak_rss_mib (load alone: $(awk -v g=$g '$1 == g && $2 == -1 {print $3}' "$rss_data") MiB)"
  awk '{print $2, $3}' "$tmp/rss.g$g"
  printf '\n\n'
done >>"$dat"
load_large=$(awk '$1 == 183 && $2 == -1 {print $3}' "$rss_data")
load_small=$(awk '$1 == 20 && $2 == -1 {print $3}' "$rss_data")

gnuplot <<GP
set terminal pngcairo size 1400,640 font "sans,11"
set output "$root/docs/performance.png"
set datafile missing "-"
set multiplot layout 1,2
set title "Tessellator alone, one thread: samples/s (median)"
set xlabel "depth"; set ylabel "million samples / s"
set logscale y; set xtics 2; set xrange [1.5:8.5]; set grid
set key below maxrows 5 font ",10"
plot "$dat" index 0 using 1:2 with linespoints lw 2 pt 7 lc rgb "#d62728" title "fdtess, torus", \
     "" index 1 using 1:2 with linespoints lw 2 pt 5 dt 2 lc rgb "#d62728" title "fdtess, mixed", \
     "" index 0 using 1:3 with linespoints lw 2 pt 7 lc rgb "#1f77b4" title "Bfr, torus", \
     "" index 1 using 1:3 with linespoints lw 2 pt 5 dt 2 lc rgb "#1f77b4" title "Bfr, mixed", \
     "" index 0 using 1:4 with linespoints lw 2 pt 7 lc rgb "#2ca02c" title "Far uniform, torus", \
     "" index 1 using 1:4 with linespoints lw 2 pt 5 dt 2 lc rgb "#2ca02c" title "Far uniform, mixed", \
     "" index 0 using 1:5 with linespoints lw 1 pt 6 lc rgb "#98df8a" title "Far, topology reused, torus", \
     "" index 1 using 1:5 with linespoints lw 1 pt 4 dt 2 lc rgb "#98df8a" title "Far, topology reused, mixed", \
     "" index 0 using 1:6 with linespoints lw 2 pt 7 lc rgb "#ff7f0e" title "CGAL (control points), torus", \
     "" index 1 using 1:6 with linespoints lw 2 pt 5 dt 2 lc rgb "#ff7f0e" title "CGAL (control points), mixed"
set title "fdtess peak RSS (-j 1, --uv none, PLY to /dev/null)"
set ylabel "MiB"; set xrange [-0.5:8.5]
set key inside right center
plot "$dat" index 2 using 1:2 with linespoints lw 2 pt 7 lc rgb "#d62728" title "cube-sphere, 200,934 faces", \
     "" index 3 using 1:2 with linespoints lw 2 pt 5 lc rgb "#9467bd" title "cube-sphere, 2,400 faces", \
     $load_large with lines dt 3 lc rgb "#d62728" title "loading alone, 200,934 faces", \
     $load_small with lines dt 3 lc rgb "#9467bd" title "loading alone, 2,400 faces"
unset multiplot
GP
echo "wrote docs/performance.png and docs/performance.dat" >&2
