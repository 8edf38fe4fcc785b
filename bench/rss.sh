#!/usr/bin/env bash
# Peak RSS against depth, against the RSS of loading the input alone: the memory targets.
#
#   bench/rss.sh [--fdtess PATH] [--runs N] [--out FILE]
#
# Writes two cube-sphere meshes with bench/make_mesh.py into a temporary folder: --grid 183
# (200,934 faces) and --grid 20 (2,400 faces). On each it measures
#   load:    fdtess info MESH                      reads the input, builds the control mesh
#   depth D: fdtess tessellate MESH -o /dev/null --format ply -d D --uv none -j 1 --stats
# at depths 0, 2, 3, 4, 5 (200k faces) and 0, 2, 4, 6, 8 (2.4k faces). Each run is repeated N
# times (default 3) and the median kept, of both /usr/bin/time's maximum resident set size and,
# for tessellate, fdtess's own getrusage peak (--stats' peak_rss_bytes). Prints a markdown table
# and the two targets: depth 8 within 2 MiB of depth 2, and every depth below 2x the load's RSS.
# --out also writes "mesh depth rss_mib" rows (load as depth -1) for bench/plot.sh.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
fdtess="$root/build-bench/fdtess"
runs=3
out=""
while (($#)); do
  case "$1" in
    --fdtess) fdtess="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "Error: unknown argument '$1'" >&2; sed -n '4p' "$0" >&2; exit 2 ;;
  esac
done
[ -x "$fdtess" ] || { echo "Error: no fdtess at $fdtess (build build-bench first)" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
python3 "$root/bench/make_mesh.py" "$tmp/large.obj" --grid 183 >/dev/null
python3 "$root/bench/make_mesh.py" "$tmp/small.obj" --grid 20 >/dev/null

median() { sort -n | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
mib() { awk -v k="$1" 'BEGIN {printf "%.1f", k / 1024}'; }

# measure MESH DEPTH: sets time_kib and stats_kib, medians over $runs (DEPTH -1: fdtess info).
measure() {
  local mesh="$1" d="$2" t=() s=() i
  for ((i = 0; i < runs; i++)); do
    if ((d < 0)); then
      /usr/bin/time -f %M -o "$tmp/time" "$fdtess" info "$mesh" >/dev/null 2>"$tmp/err"
      s+=(0)
    else
      /usr/bin/time -f %M -o "$tmp/time" "$fdtess" tessellate "$mesh" -o /dev/null \
        --format ply -d "$d" --uv none -j 1 --stats -q >/dev/null 2>"$tmp/err"
      s+=($(grep -o '"peak_rss_bytes": *[0-9]*' "$tmp/err" | grep -o '[0-9]*$' |
            awk '{print int($1 / 1024)}'))
    fi
    t+=($(tail -1 "$tmp/time"))
  done
  time_kib=$(printf '%s\n' "${t[@]}" | median)
  stats_kib=$(printf '%s\n' "${s[@]}" | median)
}

[ -z "$out" ] || echo "# mesh depth peak_rss_mib (depth -1: fdtess info, loading alone)" >"$out"
printf '| mesh | run | peak RSS, time (MiB) | peak RSS, --stats (MiB) | / load |\n'
printf '|---|---|---:|---:|---:|\n'
declare -A rss
for spec in "large:183:-1 0 2 3 4 5" "small:20:-1 0 2 4 6 8"; do
  name="${spec%%:*}" rest="${spec#*:}" grid="${rest%%:*}" depths="${rest#*:}"
  for d in $depths; do
    measure "$tmp/$name.obj" "$d"
    rss[$name:$d]=$time_kib
    load=${rss[$name:-1]}
    if ((d < 0)); then run="fdtess info (load)"; st="-"; else run="depth $d"; st=$(mib "$stats_kib"); fi
    printf '| cube-sphere %s | %s | %s | %s | %s |\n' "$grid" "$run" "$(mib "$time_kib")" "$st" \
      "$(awk -v a="$time_kib" -v b="$load" 'BEGIN {printf "%.2fx", a / b}')"
    [ -z "$out" ] || echo "$grid $d $(mib "$time_kib")" >>"$out"
  done
done

echo
d8=${rss[small:8]} d2=${rss[small:2]}
awk -v a="$d8" -v b="$d2" 'BEGIN {diff = (a - b) / 1024;
  printf "depth 8 - depth 2 (2,400 faces): %+.2f MiB: %s\n", diff,
    (diff <= 2 && diff >= -2) ? "within 2 MiB: met" : "not met"}'
for name in large small; do
  worst=0
  for key in "${!rss[@]}"; do
    [[ $key == $name:* && $key != *:-1 ]] || continue
    ((rss[$key] > worst)) && worst=${rss[$key]}
  done
  awk -v a="$worst" -v b="${rss[$name:-1]}" -v n="$name" 'BEGIN {
    printf "%s mesh: largest tessellate peak %.1f MiB = %.2fx the load'"'"'s %.1f MiB: %s\n",
      n, a / 1024, a / b, b / 1024, (a < 2 * b) ? "below 2x: met" : "not met"}'
done
