#!/bin/bash
# Re-runs the configuration-check measurements docs/COLLISION.md ("Batched
# checks") cites and writes docs/figures/check.md and check.csv: for each build
# given, bench_check's time per evaluated configuration (median of 5
# repetitions) of the reference single check, a batch of one and raked edges,
# free and colliding, on three scenes; every ratio is against the reference
# single check of the same build in the same run. With INSTRUCTIONS=1 (and
# valgrind installed) also callgrind's instructions per evaluated
# configuration, which the machine's load does not move (not for an avx512
# build: valgrind does not run AVX-512 code).
#   tools/bench/check_figures.sh [BUILD_DIR...]
#   (default: build, and build-avx and build-avx512 where they exist)
set -euo pipefail
cd "$(dirname "$0")/../.."
builds=("$@")
if [ ${#builds[@]} -eq 0 ]; then
  builds=(build)
  [ -x build-avx/tools/bench_check ] && builds+=(build-avx)
  [ -x build-avx512/tools/bench_check ] && builds+=(build-avx512)
fi
out=docs/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!docs' || echo "+changes")
machine="$(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
for b in "${builds[@]}"; do
  bin="$b/tools/bench_check"
  [ -x "$bin" ] || { echo "check_figures: no $bin (build with HANDPLAN_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
  isa=$("$b/tools/handplan" --version | sed -n 's/.*batched checker: \([a-z0-9]*\),.*/\1/p')
  echo "check_figures: $b ($isa)" >&2
  "$bin" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=json \
    >"$tmp/$isa.json"
  if [ "${INSTRUCTIONS:-0}" = "1" ] && [ "$isa" = avx512 ]; then
    echo "check_figures: no instruction counts for $b (valgrind does not run AVX-512)" >&2
  elif [ "${INSTRUCTIONS:-0}" = "1" ]; then
    for f in single/ref single/batched raked; do
      for scene in iros09-scenario1 clutter-32-seed5; do
        for kind in free colliding; do
          func='handplan::CollisionWorld::batch_free*'
          [ "$f" = single/ref ] && func='handplan::CollisionWorld::poses_free*'
          # Two runs, 64 and 192 iterations: their difference leaves out the
          # set-up (the edges are found with the same checks).
          totals=()
          for n in 64 192; do
            cg="$tmp/cg.out"
            log=$(HANDPLAN_BENCH_ITERATIONS=$n valgrind --tool=callgrind --callgrind-out-file="$cg" \
                    "--toggle-collect=handplan::CollisionWorld::forward*" "--toggle-collect=$func" "$bin" \
                    --benchmark_filter="^$f/$scene/$kind(/|\$)" --benchmark_format=json 2>/dev/null)
            totals+=("$(callgrind_annotate "$cg" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')")
          done
          total=$((totals[1] - totals[0]))
          cpe=$(echo "$log" | python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0].get("configs_per_edge", 1.0))')
          echo "$isa,$f/$scene/$kind,$total,$cpe" >>"$tmp/instructions.csv"
        done
      done
    done
  fi
done
python3 - "$tmp" "$out" "$commit" "$machine" <<'EOF'
import csv, glob, json, os, sys
tmp, out, commit, machine = sys.argv[1:]
def ns_per_config(b):
    # raked: the counter (time per evaluated configuration); single: one configuration per iteration.
    if 'ns_per_config' in b:
        return b['ns_per_config'] * 1e9  # an inverted rate counter: seconds per configuration
    scale = {'ns': 1.0, 'us': 1e3, 'ms': 1e6, 's': 1e9}[b.get('time_unit', 'ns')]
    return b['real_time'] * scale
rows = []
for path in sorted(glob.glob(os.path.join(tmp, '*.json'))):
    isa = os.path.basename(path)[:-5]
    med = {}
    for b in json.load(open(path))['benchmarks']:
        if b.get('aggregate_name') == 'median':
            med[b['run_name']] = b
    for name, b in med.items():
        kind, _, rest = name.partition('/')
        if kind == 'single':
            sub, _, rest = rest.partition('/')
            kind = 'single/' + sub
        scene, _, state = rest.rpartition('/')
        ref = med.get('single/ref/' + scene + '/' + state)
        ns = ns_per_config(b)
        rows.append(dict(isa=isa, check=kind, scene=scene, configs=state, ns_per_config=ns,
                         ratio_to_reference=ns_per_config(ref) / ns if ref else float('nan'),
                         configs_per_edge=b.get('configs_per_edge', 1.0)))
order = {'single/ref': 0, 'single/batched': 1, 'raked': 2}
rows.sort(key=lambda r: (r['scene'], r['configs'], r['isa'], order.get(r['check'], 9)))
with open(os.path.join(out, 'check.csv'), 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
instr = {}
ipath = os.path.join(tmp, 'instructions.csv')
if os.path.exists(ipath):
    for isa, name, total, cpe in csv.reader(open(ipath)):
        instr[(isa, name)] = float(total) / (128 * float(cpe))  # 192 - 64 iterations
with open(os.path.join(out, 'check.md'), 'w') as f:
    f.write(f'Generated by tools/bench/check_figures.sh at {commit} on {machine}: bench_check, median of 5 '
            'repetitions; ns per evaluated configuration; the ratio is the reference single check\'s time '
            'over the row\'s, same build, same run. Wall times are from a shared machine: compare ratios.\n\n')
    f.write('| scene | configurations | ISA | check | ns per configuration | speed-up vs reference | configurations per edge |'
            + (' instructions per configuration |' if instr else '') + '\n')
    f.write('|---|---|---|---|---|---|---|' + ('---|' if instr else '') + '\n')
    for r in rows:
        line = (f"| {r['scene']} | {r['configs']} | {r['isa']} | {r['check']} | {r['ns_per_config']:.0f} | "
                f"{r['ratio_to_reference']:.2f} | {r['configs_per_edge']:.2f} |")
        if instr:
            v = instr.get((r['isa'], f"{r['check']}/{r['scene']}/{r['configs']}"))
            line += f" {v:,.0f} |" if v else ' |'
        f.write(line + '\n')
print('check_figures: wrote', os.path.join(out, 'check.md'), file=sys.stderr)
EOF
