#!/usr/bin/env bash
# Sets up, builds and runs every test: the normal build (with -Werror), then the
# same suites under AddressSanitizer + UndefinedBehaviorSanitizer.
#   tools/run_tests.sh              both builds
#   HANDPLAN_SKIP_SANITIZE=1 tools/run_tests.sh   without the sanitizer build
#   HANDPLAN_SKIP_CROSS=1 tools/run_tests.sh      without the cross builds
#   HANDPLAN_CROSS_STEPS="install armhf firmware" tools/run_tests.sh   only those cross steps
# Then the cross builds (tools/cross/run_cross.sh, docs/CROSS.md): the suites
# for aarch64 and armhf Linux under qemu-user, and the Cortex-M7 firmware
# image (no-heap link check, run on qemu-system-arm mps2-an500, its path
# validated on the host).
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
if [ "${HANDPLAN_SKIP_CROSS:-0}" != "1" ]; then
  echo "== cross builds: aarch64 + armhf suites under qemu-user, Cortex-M7 image on mps2-an500"
  # The emulated suites run reduced seeded sweeps (qemu-user is several times
  # slower); the firmware step reuses the release build's host tools.
  HANDPLAN_HOST_BUILD=build HANDPLAN_CROSS_JOBS="$jobs" \
    HANDPLAN_CROSS_SWEEP_COUNT=${HANDPLAN_CROSS_SWEEP_COUNT:-10} \
    bash tools/cross/run_cross.sh ${HANDPLAN_CROSS_STEPS:-install aarch64 armhf firmware}
fi
