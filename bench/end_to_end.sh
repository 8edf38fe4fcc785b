#!/usr/bin/env bash
# Whole-process runs of `fdtess tessellate` against the raw throughput of the same bytes:
#
#   bench/end_to_end.sh MESH [DEPTHS="2 3 4 5 6"] [RUNS=3]
#
# For each depth and each output format (GLB while it fits in the format's 4 GiB, PLY always):
#   file  fdtess tessellate MESH -o /dev/null --format F -d D -j J        (J = 1 and 2)
#   pipe  fdtess tessellate MESH -o - --format F -d D -j J | cat > /dev/null
#   raw   head -c N /dev/zero | cat > /dev/null, N = the bytes fdtess wrote
# Median wall time of RUNS runs of each, side by side, output MB/s (10^6 bytes) and the ratio
# of fdtess's pipe rate to the raw pipe's; the peak RSS of fdtess (max over the runs). Prints a
# Markdown table. FDTESS names the binary (default build/fdtess).
set -euo pipefail
mesh=$1 depths=${2:-"2 3 4 5 6"} runs=${3:-3}
fdtess=${FDTESS:-build/fdtess}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# timed CMD...: runs CMD under /usr/bin/time in a shell; appends "wall rss_kib" to $tmp/last.
timed() { /usr/bin/time -f "%e %M" -o "$tmp/t" bash -c "$1"; cat "$tmp/t" >>"$tmp/last"; }

echo "| depth | format | bytes | -j | file s | file MB/s | pipe s | pipe MB/s | raw pipe s | raw MB/s | pipe / raw | peak RSS MiB |"
echo "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for d in $depths; do
  for f in glb ply; do
    bytes=$("$fdtess" tessellate "$mesh" -o /dev/null --format "$f" -d "$d" -q --no-progress --stats \
      --max-output-bytes 1TB 2>&1 >/dev/null | sed -n 's/.*"output_bytes":\([0-9]*\).*/\1/p' || true)
    [ -n "$bytes" ] || continue  # refused: a GLB over 4 GiB
    for j in 1 2; do
      : >"$tmp/file" ; : >"$tmp/pipe" ; : >"$tmp/raw" ; : >"$tmp/rss"
      for _ in $(seq "$runs"); do
        for what in file pipe raw; do
          : >"$tmp/last"
          case $what in
            file) timed "'$fdtess' tessellate '$mesh' -o /dev/null --format $f -d $d -j $j -q --no-progress --max-output-bytes 1TB" ;;
            pipe) timed "'$fdtess' tessellate '$mesh' -o - --format $f -d $d -j $j -q --no-progress --max-output-bytes 1TB | cat > /dev/null" ;;
            raw) timed "head -c $bytes /dev/zero | cat > /dev/null" ;;
          esac
          read -r wall rss <"$tmp/last"
          echo "$wall" >>"$tmp/$what"
          [ "$what" = raw ] || echo "$rss" >>"$tmp/rss"
        done
      done
      fs=$(median <"$tmp/file") ps=$(median <"$tmp/pipe") rs=$(median <"$tmp/raw")
      rss=$(sort -g "$tmp/rss" | tail -1)
      rate() { awk -v b="$bytes" -v s="$1" 'BEGIN {printf "%.0f", (s > 0) ? b / s / 1e6 : 0}'; }
      ratio=$(awk -v p="$ps" -v r="$rs" 'BEGIN {printf "%.2f", (p > 0) ? r / p : 0}')
      echo "| $d | $f | $bytes | $j | $fs | $(rate "$fs") | $ps | $(rate "$ps") | $rs | $(rate "$rs") | $ratio | $((rss / 1024)) |"
    done
  done
done
echo
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores"
