#!/usr/bin/env bash
# The main job: set up, build, and plan the paper's default scenario
# (config/scenarios/iros09-scenario1.json), printing the result.
#   tools/quickstart.sh [extra arguments for handplan]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
tools/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target handplan
scenario=config/scenarios/iros09-scenario1.json
if ./build/tools/handplan --help | grep -q '^ *plan'; then
  exec ./build/tools/handplan plan "$scenario" "$@"
fi
exec ./build/tools/handplan check "$scenario" "$@"
