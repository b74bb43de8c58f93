#!/bin/bash
# Regenerates the committed detour scenes (config/scenarios/detour/, docs/SCENARIOS.md):
# 16 sah_arm3 scenes from iros09-scenario2's task and 4 sah_tx90 scenes from
# tx90-scenario1's, seeds counted up from 1; a seed that yields no scene within
# make_detour's draw limit is skipped (the log says so).
#   tools/scenes/make_detour_set.sh [BUILD_DIR]
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
out=config/scenarios/detour
mkdir -p "$out"
family() {  # family PREFIX BASE COUNT OPTIONS...
  local prefix=$1 base=$2 count=$3
  shift 3
  local made=0 seed=0
  while [ "$made" -lt "$count" ]; do
    seed=$((seed + 1))
    local name
    name=$(printf '%s-%02d' "$prefix" $((made + 1)))
    if "$build/tools/scenes/make_detour" "config/scenarios/$base.json" --seed "$seed" --name "$name" \
      --out "$out/$name.json" "$@"; then
      made=$((made + 1))
    else
      echo "make_detour_set: $base seed $seed skipped"
    fi
  done
}
family detour iros09-scenario2 16 --blocker-min 0.04 --blocker-max 0.12 --reference-checks 60000
family detour-tx90 tx90-scenario1 4 --jitter 0.06 --blocker-min 0.05 --blocker-max 0.25 --spread-cover 1.02 \
  --reference-checks 100000
