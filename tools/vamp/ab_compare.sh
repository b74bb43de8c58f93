#!/usr/bin/env bash
# Interleaved timing of handplan's rrtc (no smoothing) and VAMP's RRT-Connect
# on the same imported problems: per problem one handplan plan, then one
# vamp_mbm run, back to back, so that both see the same machine load. Prints
# the per-problem times and the medians and their ratio.
#   tools/vamp/ab_compare.sh HANDPLAN VAMP_MBM panda|ur5 PROBLEM.json...
set -euo pipefail
hp=$1; vamp=$2; robot=$3; shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in "$@"; do
  h=$(taskset -c 0 "$hp" plan "$p" --planner rrtc --no-smoothing --seed 1 --json 2>/dev/null |
      python3 -c "import json,sys; d=json.load(sys.stdin); print(d['time_us'] if d['solved'] else 'nan', d['collision_checks'])" || echo "nan 0")
  v=$(taskset -c 0 "$vamp" "$robot" "$tmp" "$p" | cut -d, -f2,3)
  echo "$(basename "$p" .json) $h ${v/,/ }"
done | python3 -c "
import sys, statistics, math
rows=[l.split() for l in sys.stdin]
for r in rows: print(' '.join(r))
h=[float(r[1]) for r in rows if r[1]!='nan']
v=[float(r[4]) for r in rows if r[3]=='1']
mh, mv = statistics.median(h), statistics.median(v)
print('handplan rrtc median %.0f us over %d solved; VAMP median %.1f us over %d solved; ratio %.0f' % (mh, len(h), mv, len(v), mh/mv))
"
