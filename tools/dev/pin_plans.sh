#!/bin/bash
# Regenerates the plan pins (tests/planner/plan_pins.txt): every committed scene
# (config/scenarios/**) planned by pmd, pmd-connect, prm and rrtc for seeds
# 1..10 with the scene's own parameters, by the planner suite's pin test
# itself (tests/planner/test_plan_pins.cpp), so that the pins and the check
# are the same code. x86-64 only (the pins are that ISA's). A commit that
# changes the pins says why in its body (CONTRIBUTING.md).
#   tools/dev/pin_plans.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
if [ "$(uname -m)" != x86_64 ]; then
  echo "pin_plans.sh: the pins are x86-64's; this machine is $(uname -m)" >&2
  exit 2
fi
cmake --build "$build" --target handplan_tests_planner
out=tests/planner/plan_pins.txt
HANDPLAN_WRITE_PLAN_PINS="$PWD/$out.new" "$build/tests/handplan_tests_planner" --no-skip -tc="plan pins: write*"
mv "$out.new" "$out"
echo "pin_plans.sh: wrote $out ($(grep -vc '^#' "$out") pins)"
git --no-pager diff --stat -- "$out" || true
