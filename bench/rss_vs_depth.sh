#!/usr/bin/env bash
# Peak memory against subdivision depth: fdtess's streaming tessellation beside OpenSubdiv's
# uniform refinement (bench/osd_uniform.cpp), on the same mesh, in the same run.
#
#   bench/rss_vs_depth.sh [--grid N] [--depths "0 1 2 3 4 5 6"] [--osd-max-gib G]
#                         [--small-depth D] [--no-files]
#
# Builds build-bench/ (Release, FDTESS_BUILD_BENCH=ON), writes the cube-sphere of
# bench/make_mesh.py (6 x N x N quads; N = 183: 200,934 faces) into a temporary folder and, at
# each depth, runs under /usr/bin/time -v:
#   fdtess tessellate MESH -o OUT -d D --stats    OUT.glb, or OUT.gltf + .bin parts where the
#                                                 output is past GLB's 4 GiB limit
#   fdtess tessellate MESH -o /dev/null -d D --stats
#   osd_uniform MESH D                            skipped where its RSS would pass G GiB
# then the same at depth 8 (--small-depth) on data/torus_4x4.obj and data/spot.obj, and
# `fdtess info` on each mesh: the memory of reading the input and building the control mesh.
# Peak RSS is what each program reports from getrusage (fdtess: --stats' peak_rss_bytes);
# time -v's maximum resident set size is printed beside it as an independent check. Each output
# is removed right after its run, the temporary folder at the end. --no-files writes only to
# /dev/null (for a disk too small for the 40 GB of depth 6).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-bench"
grid=183
depths="0 1 2 3 4 5 6"
small_depth=8
osd_max_gib=8
write_files=1
# Free space left on the temporary folder's disk after the largest output: the disk is shared.
disk_headroom=$((5 * 1024 * 1024 * 1024))

usage() { sed -n '5,6p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while (($#)); do
  case "$1" in
    --grid) grid="$2"; shift 2 ;;
    --depths) depths="$2"; shift 2 ;;
    --osd-max-gib) osd_max_gib="$2"; shift 2 ;;
    --small-depth) small_depth="$2"; shift 2 ;;
    --no-files) write_files=0; shift ;;
    -h|--help) usage ;;
    *) echo "Error: unknown argument '$1'" >&2; usage ;;
  esac
done

for tool in cmake python3 /usr/bin/time; do
  command -v "$tool" >/dev/null || { echo "Error: $tool is needed" >&2; exit 1; }
done

echo "== build ($build)" >&2
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFDTESS_BUILD_BENCH=ON \
  -DFDTESS_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target fdtess osd_uniform -j"$(nproc)" >/dev/null
fdtess="$build/fdtess"
osd="$build/bench/osd_uniform"
"$fdtess" tessellate --help >/dev/null 2>&1 ||
  { echo "Error: this fdtess has no tessellate command" >&2; exit 1; }

tmp="$(mktemp -d "${TMPDIR:-/tmp}/fdtess-bench.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
mesh="$tmp/cube_sphere_$grid.obj"
python3 "$root/bench/make_mesh.py" "$mesh" --grid "$grid"

# json FILE KEY: KEY of the JSON object on FILE's last line ("" if absent or not JSON).
json() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
try:
    value = json.loads(lines[-1]).get(sys.argv[2], "") if lines else ""
except ValueError:
    value = ""
print(value)
EOF
}
mib() { [[ -n "$1" ]] && awk -v b="$1" 'BEGIN { printf "%.1f", b / 1048576 }' || echo "-"; }
ratio() {
  [[ -n "$1" && -n "$2" ]] && awk -v a="$1" -v b="$2" 'BEGIN { printf "x%.2f", a / b }' || echo ""
}

# timed NAME CMD...: runs CMD with stdout and stderr in $tmp/NAME.{out,err} and time -v's report
# in $tmp/NAME.time; sets rc and time_rss (bytes).
timed() {
  local name="$1"; shift
  rc=0
  /usr/bin/time -v -o "$tmp/$name.time" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err" || rc=$?
  time_rss=$(awk -F: '/Maximum resident set size/ { print $2 * 1024 }' "$tmp/$name.time")
  if ((rc != 0)); then
    echo "Warning: '$*' exited $rc: $(tail -n 1 "$tmp/$name.err")" >&2
  fi
}

# The output of `fdtess info MESH -d D --json`, cached per mesh and depth.
predicted() {  # MESH DEPTH KEY
  local file
  file="$tmp/info_$(basename "$1")_$2.json"
  [[ -s "$file" ]] || "$fdtess" info "$1" -d "$2" --json | tr -d '\n' >"$file"
  json "$file" "$3"
}

# fdtess_file MESH DEPTH: tessellates into a file; sets out_bytes (over every file written),
# out_format, stats_rss, file_rss, vertices (empty where the run was not made).
fdtess_file() {
  local mesh="$1" d="$2"
  out_bytes="" out_format="" stats_rss="" file_rss="" vertices=""
  ((write_files)) || { out_format="not written"; return; }
  local v t need free
  v=$(predicted "$mesh" "$d" output_vertices)
  t=$(predicted "$mesh" "$d" output_triangles)
  need=$((24 * v + 12 * t))  # float32 position + normal per vertex, uint32 indices
  free=$(($(df -P -B1 "$tmp" | awk 'NR == 2 { print $4 }')))
  if ((need + disk_headroom > free)); then
    out_format="not written: needs $(mib "$need") MiB, $(mib "$free") MiB free"
    return
  fi
  # GLB stores its lengths in 32 bits; past that the .gltf writer cuts the output into parts.
  out_format=glb
  ((need < 4294967296 - 1048576)) || out_format=gltf
  local out="$tmp/out/out.$out_format"
  mkdir -p "$tmp/out"
  timed file "$fdtess" tessellate "$mesh" -o "$out" -d "$d" --stats -q
  if ((rc == 0)); then
    out_bytes=$(find "$tmp/out" -type f -printf '%s\n' | awk '{ n += $1 } END { print n }')
    stats_rss=$(json "$tmp/file.err" peak_rss_bytes)
    vertices=$(json "$tmp/file.err" output_vertices)
    file_rss=$time_rss
  fi
  rm -rf "$tmp/out"
  if [[ "$out_format" == gltf ]]; then
    out_format="gltf+bin"
  fi
}

# fdtess_null MESH DEPTH: tessellates to /dev/null (GLB, or .gltf with the buffers embedded
# where GLB cannot hold it); sets null_stats_rss (its own report), null_format.
fdtess_null() {
  local mesh="$1" d="$2" v t
  v=$(predicted "$mesh" "$d" output_vertices)
  t=$(predicted "$mesh" "$d" output_triangles)
  null_format=glb
  ((24 * v + 12 * t < 4294967296 - 1048576)) || null_format=gltf
  timed null "$fdtess" tessellate "$mesh" -o /dev/null --format "$null_format" -d "$d" --stats -q
  null_stats_rss=""
  if ((rc == 0)); then
    null_stats_rss=$(json "$tmp/null.err" peak_rss_bytes)
  fi
}

# osd_run MESH DEPTH: sets osd_rss (or osd_note), osd_time_rss, osd_vertices.
osd_run() {
  timed osd "$osd" "$1" "$2" --max-rss-gib "$osd_max_gib"
  osd_rss="" osd_time_rss="" osd_vertices="" osd_note=""
  if ((rc != 0)); then
    osd_note="failed (exit $rc)"
  elif [[ "$(json "$tmp/osd.out" skipped)" == True ]]; then
    local estimate
    estimate=$(mib "$(json "$tmp/osd.out" estimated_rss_bytes)")
    osd_note="not run: est. $estimate MiB > $osd_max_gib GiB"
  else
    osd_rss=$(json "$tmp/osd.out" peak_rss_bytes)
    osd_time_rss=$time_rss
    osd_vertices=$(json "$tmp/osd.out" vertices)
  fi
}

# table_line CELL...: one Markdown table row.
table_line() {
  local line="|" cell
  for cell in "$@"; do line+=" $cell |"; done
  echo "$line"
}

header() {
  table_line mesh depth "output vertices" "output (MiB)" growth format \
    "fdtess peak RSS (MiB)" "time -v" "to /dev/null" \
    "OSD vertices" "OSD peak RSS (MiB)" "time -v" "OSD / fdtess"
  table_line --- ---: ---: ---: ---: --- ---: ---: ---: ---: ---: ---: ---:
}

# row MESH DEPTH: runs all three and prints one table row; remembers fdtess's RSS at depth >= 1
# for the summary.
previous_bytes=""
row() {
  local mesh="$1" d="$2" name growth=""
  name=$(basename "$mesh" .obj)
  echo "== $name depth $d" >&2
  fdtess_file "$mesh" "$d"
  fdtess_null "$mesh" "$d"
  osd_run "$mesh" "$d"
  [[ -n "$previous_bytes" ]] && growth=$(ratio "$out_bytes" "$previous_bytes")
  previous_bytes=$out_bytes
  local rss=${stats_rss:-$null_stats_rss}  # the file run's, else (--no-files) /dev/null's
  [[ -n "$rss" && "$d" -ge 1 ]] && fdtess_rss_seen+=("$rss")
  table_line "$name" "$d" "${vertices:-$(predicted "$mesh" "$d" output_vertices)}" \
    "$(mib "$out_bytes")" "$growth" "$out_format" \
    "$(mib "$stats_rss")" "$(mib "$file_rss")" "$(mib "$null_stats_rss")" \
    "${osd_vertices:-$osd_note}" "$(mib "$osd_rss")" "$(mib "$osd_time_rss")" \
    "$(ratio "$osd_rss" "$rss")"
}

# info_row MESH: RSS of reading the mesh and building the control mesh, nothing tessellated.
info_row() {
  timed info "$fdtess" info "$1"
  echo "| $(basename "$1" .obj) | $(mib "$time_rss") |"
}

echo "# Peak RSS against depth"
echo
echo "$("$fdtess" --version), OpenSubdiv $("$osd" --version); $(nproc) cores," \
  "$(grep -m 1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')," \
  "$(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo) RAM"
echo
echo "## Input only: \`fdtess info MESH\` (time -v maximum RSS)"
echo
echo "| mesh | peak RSS (MiB) |"
echo "|---|---:|"
info_row "$mesh"
info_row "$root/data/torus_4x4.obj"
info_row "$root/data/spot.obj"

echo
echo "## Cube-sphere, $((6 * grid * grid)) faces"
echo
header
fdtess_rss_seen=()
for d in $depths; do row "$mesh" "$d"; done
if ((${#fdtess_rss_seen[@]})); then
  sorted=$(printf '%s\n' "${fdtess_rss_seen[@]}" | sort -n)
  spread=$(($(tail -n 1 <<<"$sorted") - $(head -n 1 <<<"$sorted")))
  echo
  echo "fdtess peak RSS over depths >= 1: $(mib "$(head -n 1 <<<"$sorted")") to" \
    "$(mib "$(tail -n 1 <<<"$sorted")") MiB (spread $(mib "$spread") MiB)"
fi

echo
echo "## Small meshes, depth $small_depth"
echo
header
for m in torus_4x4 spot; do
  previous_bytes=""
  row "$root/data/$m.obj" "$small_depth"
done
