#!/usr/bin/env bash
# Sets up, builds and runs every test: the normal build (with -Werror), then the
# same suites under AddressSanitizer + UndefinedBehaviorSanitizer.
#   tools/run_tests.sh              both builds
#   HANDPLAN_SKIP_SANITIZE=1 tools/run_tests.sh   the normal build only
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
tools/setup.sh
jobs=$(nproc)

build_and_test() {
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DHANDPLAN_WERROR=ON "$@"
  cmake --build "$dir" -j "$jobs"
  ctest --test-dir "$dir" --output-on-failure -j "$jobs"
}

echo "== release build + tests"
build_and_test build -DCMAKE_BUILD_TYPE=Release
if [ "${HANDPLAN_SKIP_SANITIZE:-0}" != "1" ]; then
  echo "== ASan + UBSan build + tests"
  # The sanitizer build runs every test with reduced seeded sweeps (the
  # sanitizers slow the planner about tenfold): 10 cases or seeds per sweep.
  HANDPLAN_SWEEP_COUNT=${HANDPLAN_ASAN_SWEEP_COUNT:-10} \
    build_and_test build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDPLAN_SANITIZE=ON -DHANDPLAN_BUILD_BENCHMARKS=OFF
fi
