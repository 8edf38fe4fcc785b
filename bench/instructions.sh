#!/usr/bin/env bash
# Instructions per limit sample of each method of bench/tessellate, counted by callgrind, which
# counts instructions, not seconds: the same binary and inputs give the same count whatever else
# the machine is doing (perf stat -e instructions is "not supported" in this machine's container).
#
#     bench/instructions.sh [--depth D] [--methods "Fdtess Bfr FarFull FarPrimvar"]
#                           [--meshes "torus mixed"] [--keep DIR]
#
# Run from the repository's root. Builds build-bench/ (Release, -DFDTESS_BUILD_BENCH=ON), then
# for each method and mesh runs `tessellate --instructions METHOD MESH D` under
# `valgrind --tool=callgrind --instr-atstart=no`: the program makes one untimed warm-up pass,
# then switches instrumentation on for exactly one pass (fdtess_bench_measured_pass), so set-up,
# mesh generation and the warm-up are not counted. Prints one row per run: instructions (Ir),
# samples as the method produces them, distinct lattice vertices, and instructions per each.
# --keep DIR keeps the callgrind.out files there, for `callgrind_annotate --inclusive=yes FILE`.
# Needs valgrind (scripts/setup installs it). At depth 6 the whole default set takes about 2 minutes.
set -euo pipefail

depth=6
methods="Fdtess Bfr FarFull FarPrimvar"
meshes="torus mixed"
keep=""
while (($#)); do
  case "$1" in
    --depth) depth="$2"; shift 2 ;;
    --methods) methods="$2"; shift 2 ;;
    --meshes) meshes="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    *) echo "usage: $0 [--depth D] [--methods LIST] [--meshes LIST] [--keep DIR]" >&2; exit 2 ;;
  esac
done

command -v valgrind >/dev/null || { echo "Error: valgrind not found (scripts/setup installs it)" >&2; exit 1; }
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DFDTESS_BUILD_BENCH=ON >/dev/null
cmake --build build-bench --target tessellate -j2 >/dev/null
bin=build-bench/bench/tessellate

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "$keep" ] && mkdir -p "$keep"

printf '| method | mesh | depth | instructions | samples | vertices | instr/sample | instr/vertex |\n'
printf '|---|---|---:|---:|---:|---:|---:|---:|\n'
for mesh in $meshes; do
  for method in $methods; do
    out="$work/callgrind.out.$method.$mesh.$depth"
    json="$(valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out" \
              "$bin" --instructions "$method" "$mesh" "$depth" 2>"$work/log")" ||
      { cat "$work/log" >&2; exit 1; }
    # "totals:" sums the instrumented region only ("summary:" reads 0 under --instr-atstart=no).
    ir="$(grep -E '^totals:' "$out" | awk '{print $2}')"
    samples="$(sed -E 's/.*"samples":([0-9]+).*/\1/' <<<"$json")"
    vertices="$(sed -E 's/.*"vertices":([0-9]+).*/\1/' <<<"$json")"
    awk -v m="$method" -v s="$mesh" -v d="$depth" -v ir="$ir" -v n="$samples" -v v="$vertices" \
      'BEGIN { printf "| %s | %s | %d | %.0f | %d | %d | %.1f | %.1f |\n", m, s, d, ir, n, v, ir / n, ir / v }'
    [ -n "$keep" ] && cp "$out" "$keep/"
  done
done
