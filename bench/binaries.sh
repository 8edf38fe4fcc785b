#!/usr/bin/env bash
# Two or more fdtess binaries side by side, at -j 1 and -j 2, runs alternating:
#
#   bench/binaries.sh MESH DEPTH RUNS BINARY...
#
# Each round runs every binary at -j 1 then -j 2 (PLY to /dev/null, so that the disk plays no
# part), so that a change in the machine's speed during the run falls on all of them alike.
# Prints, per binary and thread count, the median wall and CPU time and the largest peak RSS,
# and per binary the -j 2 speed-up twice: the ratio of the medians, and the median of the
# ratios within a round (each -j 1 run against the -j 2 run right after it). A run at
# --max-output-bytes 0 is refused after the control mesh and the set-up, so DEPTH=refused times
# the serial stages alone (reading, building, planning), at depth 5.
set -euo pipefail
[ $# -ge 4 ] || { sed -n '4p' "$0" >&2; exit 2; }
mesh=$1 depth=$2 runs=$3
shift 3
limit=1000000000000  # /dev/null holds any size
if [ "$depth" = refused ]; then depth=5 limit=0; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for round in $(seq "$runs"); do
  for b in $(seq $#); do
    bin=${!b}
    for j in 1 2; do
      /usr/bin/time -f "%e %U %S %M" -o "$tmp/t" "$bin" tessellate "$mesh" -o /dev/null \
        --format ply -d "$depth" -j "$j" --no-progress --max-output-bytes "$limit" \
        >/dev/null 2>&1 || true
      echo "$b $j $round $(tail -1 "$tmp/t")" >>"$tmp/runs"
    done
  done
done

python3 - "$tmp/runs" "$@" <<'EOF'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
binaries = sys.argv[2:]
print("| binary | -j | median wall s | median CPU s | peak RSS MiB |")
print("|---|---:|---:|---:|---:|")
summary = []
for b, name in enumerate(binaries, 1):
    walls = {}
    for j in ("1", "2"):
        sel = [r for r in rows if r[0] == str(b) and r[1] == j]
        wall = [float(r[3]) for r in sel]
        cpu = [float(r[4]) + float(r[5]) for r in sel]
        rss = max(int(r[6]) for r in sel) / 1024
        walls[j] = {r[2]: float(r[3]) for r in sel}
        print(f"| {name} | {j} | {statistics.median(wall):.3f} | {statistics.median(cpu):.3f} | {rss:.1f} |")
    m1 = statistics.median(walls["1"].values())
    m2 = statistics.median(walls["2"].values())
    paired = [walls["1"][k] / walls["2"][k] for k in walls["1"]]
    summary.append(f"{name}: -j 2 speed-up {m1 / m2:.2f} (ratio of medians), "
                   f"{statistics.median(paired):.2f} (median of {len(paired)} paired ratios: "
                   + " ".join(f"{p:.2f}" for p in sorted(paired)) + ")")
print()
print("\n".join(summary))
EOF
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
