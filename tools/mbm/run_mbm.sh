#!/usr/bin/env bash
# The MotionBenchMaker run (docs/BENCHMARKS.md, "MotionBenchMaker"): imports
# the shared Panda and UR5 (their own grippers, fingers fixed) and every
# problem of the shared sets, plans each problem once (seed 1) with handplan's
# rrtc (without and with smoothing) and prm, and with OMPL's RRTConnect
# through handplan-ompl-bench; checks every path with `handplan validate` at
# 1/1024 rad per sample; prints per set: solved, valid, median and p95 time,
# median checks, beside VAMP's figures. A benchmark, not a test (minutes).
#   tools/mbm/run_mbm.sh [BUILD_DIR] [OUT_DIR] [SETS...]
#   SETS: e.g. panda/box_panda (default: every set of both robots)
#   MBM_LIMIT=N plans only the first N problems of each set.
#   MBM_VARIANTS="rrtc rrtc-nosmooth prm" the handplan runs (default all three);
#   MBM_OMPL=0 skips OMPL; VAMP_MBM=path/to/vamp_mbm (tools/vamp/build_and_run_vamp.sh)
#   also runs VAMP's RRT-Connect on every problem and validates its paths.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
out=${2:-$build/mbm}
shift $(( $# > 2 ? 2 : $# )) || true
shared=${HANDPLAN_SHARED_DIR:-$here/../shared}/data
hp=$build/tools/handplan
ob=$build/tools/ompl_bench/handplan-ompl-bench
limit=${MBM_LIMIT:-100}
[ -x "$hp" ] || { echo "run_mbm: $hp not built" >&2; exit 2; }
[ -d "$shared/motionbenchmaker" ] || { echo "run_mbm: no $shared/motionbenchmaker" >&2; exit 2; }
mkdir -p "$out/robots"

sets=("$@")
if [ ${#sets[@]} -eq 0 ]; then
  for r in panda ur5; do
    for d in "$shared/motionbenchmaker/$r/problems"/*/; do sets+=("$r/$(basename "$d")"); done
  done
fi

for r in panda ur5; do
  if [ ! -f "$out/robots/$r.json" ]; then
    "$hp" import-urdf "$shared/robots-vamp/$r/$r.urdf" --srdf "$shared/robots-vamp/$r/$r.srdf" \
      -o "$out/robots/$r.json" --quiet
  fi
done

for set in "${sets[@]}"; do
  robot=${set%%/*}
  name=${set#*/}
  src=$shared/motionbenchmaker/$robot/problems/$name
  dir=$out/$robot/$name
  mkdir -p "$dir/problems" "$dir/results" "$dir/ompl"
  # 1/1024 rad per sample on the widest joint: validate's resolution in normalized units.
  res=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print((1/1024)/max(x['range'][1]-x['range'][0] for x in d['dofs']))" "$out/robots/$robot.json")
  n=0
  for scene in "$src"/scene*.yaml; do
    id=$(basename "$scene" .yaml); id=${id#scene}
    n=$((n + 1)); [ "$n" -le "$limit" ] || break
    p=$dir/problems/problem$id.json
    [ -f "$p" ] || "$hp" import-moveit --robot "$out/robots/$robot.json" "$scene" "$src/request$id.yaml" -o "$p" --quiet >/dev/null
    for variant in ${MBM_VARIANTS:-rrtc rrtc-nosmooth prm}; do
      planner=${variant%-nosmooth}
      extra=(); [ "$variant" = rrtc-nosmooth ] && extra=(--no-smoothing)
      r=$dir/results/problem$id.$variant.json
      set +e
      "$hp" plan "$p" --planner "$planner" --seed 1 "${extra[@]}" --json --out "$r" >/dev/null 2>"$r.err"
      rc=$?
      if [ $rc -eq 0 ]; then
        "$hp" validate "$p" "$r" --resolution "$res" >"$r.valid" 2>&1; echo "validate_exit $?" >>"$r.valid"
      fi
      set -e
      echo "$rc" >"$r.rc"
    done
    if [ -x "$ob" ] && [ "${MBM_OMPL:-1}" != 0 ]; then
      "$ob" "$p" --planners ompl-rrtconnect --runs 1 --seed 1 --json --csv "$dir/ompl/problem$id.csv" \
        --log "$dir/ompl/problem$id.log" --paths "$dir/ompl" >/dev/null 2>"$dir/ompl/problem$id.err" || true
      f=$dir/ompl/problem$id-ompl-rrtconnect-1.json
      if [ -f "$f" ]; then
        set +e; "$hp" validate "$p" "$f" --resolution "$res" >"$f.valid" 2>&1; echo "validate_exit $?" >>"$f.valid"; set -e
      fi
    fi
    printf '\r%s %s' "$set" "$n" >&2
  done
  echo >&2
  if [ -n "${VAMP_MBM:-}" ]; then
    mkdir -p "$dir/vamp"
    taskset -c 0 "$VAMP_MBM" "$robot" "$dir/vamp" $(ls "$dir"/problems/problem*.json | head -n "$limit") >"$dir/vamp/vamp.csv"
    for f in "$dir"/vamp/*.vamp.json "$dir"/vamp/*.vamp-simplified.json; do
      [ -f "$f" ] || continue
      id=$(basename "$f"); id=${id%%.*}
      set +e; "$hp" validate "$dir/problems/$id.json" "$f" --resolution "$res" >"$f.valid" 2>&1; echo "validate_exit $?" >>"$f.valid"; set -e
    done
  fi
done
python3 "$here/tools/mbm/summarize_mbm.py" "$out" "${sets[@]}"
