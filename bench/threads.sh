#!/usr/bin/env bash
# tessellate -j 1 against -j 2 on one mesh, runs alternating, whole process timed by
# /usr/bin/time (wall, CPU, peak RSS), output to /dev/null so that the disk plays no part:
#
#   bench/threads.sh MESH [DEPTH=5] [RUNS=5] [FORMAT=ply]
#
# Prints one line per run and the medians; checks that both thread counts give the same bytes
# (md5 of the output through a pipe). FDTESS names the binary (default build/fdtess).
set -euo pipefail
mesh=$1 depth=${2:-5} runs=${3:-5} format=${4:-ply}
fdtess=${FDTESS:-build/fdtess}
limit=1000000000000  # /dev/null holds any size: depth 6 of a large mesh passes the default limit
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for i in $(seq "$runs"); do
  for j in 1 2; do
    /usr/bin/time -f "%e %U %S %M" -o "$tmp/t" \
      "$fdtess" tessellate "$mesh" -o /dev/null --format "$format" -d "$depth" -j "$j" --no-progress \
      --max-output-bytes "$limit"
    read -r wall user sys rss <"$tmp/t"
    echo "run $i -j $j: wall $wall s, cpu $(echo "$user + $sys" | bc) s, rss $((rss / 1024)) MiB"
    echo "$wall" >>"$tmp/wall$j"
  done
done
median() { sort -g "$1" | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
m1=$(median "$tmp/wall1") m2=$(median "$tmp/wall2")
echo "median wall: -j 1 $m1 s, -j 2 $m2 s, speed-up $(echo "scale=2; $m1 / $m2" | bc)"
if [ "${CHECK_BYTES:-1}" = 1 ]; then
  a=$("$fdtess" tessellate "$mesh" -o - --format "$format" -d "$depth" -j 1 --no-progress --max-output-bytes "$limit" | md5sum)
  b=$("$fdtess" tessellate "$mesh" -o - --format "$format" -d "$depth" -j 2 --no-progress --max-output-bytes "$limit" | md5sum)
  [ "$a" = "$b" ] && echo "output identical: $a" || { echo "OUTPUT DIFFERS: $a / $b"; exit 1; }
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
