#!/usr/bin/env bash
# Draco output against the uncompressed GLB and against gltf-transform's `draco` command on
# that same GLB, in the same run: sizes and encode throughput for the bundled meshes at depths
# 3..6, then peak RSS against depth on data/spot.obj while the output grows from one Draco chunk
# to dozens.
#
#   bench/draco_vs_depth.sh [--depths "3 4 5 6"] [--rss-depths "5 6 7 8 9"]
#                           [--gltf-transform-max-depth D] [--bench PATH]
#
# Builds build-bench/ (Release, FDTESS_BUILD_BENCH=ON) and runs bench/draco_bench (the library's
# write_tessellation, timed around the write) and tests/gltf-transform's CLI (scripts/setup
# installs it) under /usr/bin/time -v, whose maximum resident set size is the peak RSS given for
# gltf-transform; fdtess's comes from getrusage. gltf-transform runs with its defaults but the
# options fdtess's defaults match: 14/10 quantization bits, encoder speed 3 (level 7),
# edgebreaker. Outputs live in a temporary folder, removed at the end.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-bench"
depths="3 4 5 6"
rss_depths="5 6 7 8 9"
gt_max_depth=8
bench=""  # --bench: a draco_bench already built, instead of building build-bench/

while (($#)); do
  case "$1" in
    --depths) depths="$2"; shift 2 ;;
    --rss-depths) rss_depths="$2"; shift 2 ;;
    --gltf-transform-max-depth) gt_max_depth="$2"; shift 2 ;;
    --bench) bench="$2"; shift 2 ;;
    *) sed -n '6,7p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2 ;;
  esac
done

if [ -z "$bench" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFDTESS_BUILD_BENCH=ON -DFDTESS_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j2 --target draco_bench >/dev/null
  bench="$build/bench/draco_bench"
fi
gltf_transform=(node "$root/tests/gltf-transform/node_modules/@gltf-transform/cli/bin/cli.js")
[ -f "${gltf_transform[1]}" ] || { echo "draco_vs_depth.sh: run scripts/setup (gltf-transform)" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
json() { sed -n "s/.*\"$2\":\([0-9.]*\).*/\1/p" <<<"$1"; }
mib() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1048576 }'; }
kib() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1024 }'; }
# Runs a command under time -v; sets seconds and rss_kib from its report.
timed() {
  /usr/bin/time -v "$@" >"$tmp/out.txt" 2>"$tmp/time.txt"
  rss_kib=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$tmp/time.txt")
  seconds=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$tmp/time.txt" |
            awk -F: '{ s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; print s }')
}
gt_draco() {
  timed "${gltf_transform[@]}" draco "$1" "$2" --method edgebreaker --encode-speed 3 \
    --decode-speed 3 --quantize-position 14 --quantize-normal 10
}

echo "## sizes and throughput (KiB = 2^10 bytes; throughput: output vertices per second)"
echo
echo "| mesh | depth | vertices | chunks | .glb KiB | Draco KiB | ratio | fdtess Draco s | Mvert/s | gltf-transform draco KiB | its s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for mesh in "$root"/data/*.obj; do
  name="$(basename "$mesh" .obj)"
  for d in $depths; do
    plain="$("$bench" "$mesh" "$d" "$tmp/plain.glb")"
    draco="$("$bench" "$mesh" "$d" "$tmp/draco.glb" --draco)"
    gt_draco "$tmp/plain.glb" "$tmp/gt.glb"
    v=$(json "$draco" vertices); s=$(json "$draco" seconds)
    printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$name" "$d" "$v" \
      "$(json "$draco" chunks)" "$(kib "$(json "$plain" bytes)")" "$(kib "$(json "$draco" bytes)")" \
      "$(awk -v a="$(json "$plain" bytes)" -v b="$(json "$draco" bytes)" 'BEGIN { printf "%.1f", a / b }')" \
      "$s" "$(awk -v v="$v" -v s="$s" 'BEGIN { printf "%.2f", v / s / 1e6 }')" \
      "$(kib "$(stat -c %s "$tmp/gt.glb")")" "$seconds"
    rm -f "$tmp"/*.glb
  done
done

echo
echo "## peak RSS against depth, data/spot.obj (default chunk of 2^20 vertices)"
echo
echo "| depth | vertices | chunks | Draco MiB | fdtess Draco peak RSS MiB | fdtess Draco s | gltf-transform draco peak RSS MiB | its s |"
echo "|---|---|---|---|---|---|---|---|"
for d in $rss_depths; do
  draco="$("$bench" "$root/data/spot.obj" "$d" "$tmp/draco.glb" --draco)"
  gt_rss="-"; gt_s="-"
  if ((d <= gt_max_depth)); then
    "$bench" "$root/data/spot.obj" "$d" "$tmp/plain.glb" >/dev/null
    gt_draco "$tmp/plain.glb" "$tmp/gt.glb"
    gt_rss="$(mib $((rss_kib * 1024)))"; gt_s="$seconds"
  fi
  printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$d" "$(json "$draco" vertices)" \
    "$(json "$draco" chunks)" "$(mib "$(json "$draco" bytes)")" \
    "$(mib "$(json "$draco" peak_rss_bytes)")" "$(json "$draco" seconds)" "$gt_rss" "$gt_s"
  rm -f "$tmp"/*.glb
done
