#!/bin/bash
# Regenerates every measured figure under docs/figures/ (each script writes
# the machine, the commit and its command into its files):
#   check.md/.csv          tools/bench/check_figures.sh  (ns and instructions per check)
#   planners.md/.csv, connect-*.md/.csv
#                          tools/bench/planner_figures.sh (every planner, every scene)
#   ompl.md/.csv           tools/bench/ompl_figures.sh    (handplan beside OMPL)
#   scaling.md/.csv/.svg   tools/bench/scaling_figures.sh (obstacle count 1..64, both arms)
# A benchmark, not a test: about half an hour on a 2-core machine with the
# default run counts. Run it on a quiet machine from a release build
# configured with HANDPLAN_BUILD_BENCHMARKS and HANDPLAN_BUILD_DEV_TOOLS.
#   tools/bench/report.sh [BUILD_DIR] [RUNS]     (default build, 30 seeds per planner row)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
runs=${2:-30}
start=$SECONDS
part() { echo "report: $1 ($((SECONDS - start)) s so far)" >&2; }
part "check figures"
INSTRUCTIONS=${INSTRUCTIONS:-0} bash tools/bench/check_figures.sh "$build"
part "planner figures"
bash tools/bench/planner_figures.sh "$build" "$runs"
part "OMPL figures"
bash tools/bench/ompl_figures.sh "$build" "$((runs * 2))"
part "scaling figures"
bash tools/bench/scaling_figures.sh "$build"
part "done: docs/figures/"
