#!/usr/bin/env bash
# Sets up, builds and runs every test (what CI runs, .ci/run):
#   1. the release build (-Werror) and every suite (ctest), the viewer's test
#      in Debian's headless chromium and the Python module's tests among them;
#   2. the core's suites again under AddressSanitizer + UndefinedBehaviorSanitizer;
#   3. the cross builds (tools/cross/run_cross.sh, docs/CROSS.md): every suite
#      for aarch64 and armhf Linux under qemu-user, and the Cortex-M7 firmware
#      image (no-heap link check, run on qemu-system-arm mps2-an500, its path
#      validated on the host).
# Environment:
#   HANDPLAN_SKIP_SANITIZE=1     without step 2
#   HANDPLAN_SANITIZE_ALL=1      step 2 builds and runs every suite, not only the core's
#   HANDPLAN_SKIP_CROSS=1        without step 3
#   HANDPLAN_CROSS_STEPS="install armhf firmware"   only those cross steps
#   HANDPLAN_ASAN_SWEEP_COUNT (default 10), HANDPLAN_CROSS_SWEEP_COUNT (default 3): the reduced sweeps
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
tools/setup.sh --browser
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
  echo "== ASan + UBSan build + tests (the core's suites)"
  # The sanitizer build runs the suites of the core -- geometry, planner, SIL
  # (HAL, mock, firmware API), the C API and the controller process -- with
  # reduced seeded sweeps (the sanitizers slow the planner about tenfold): 10
  # cases or seeds per sweep. The host tools' suite (CLI, scenes, fitting,
  # scaling) runs in the release build and under both emulators; with
  # HANDPLAN_SANITIZE_ALL=1 it runs here too.
  asan_targets=(--target handplan_tests_geometry handplan_tests_planner handplan_tests_sil
                handplan_c_api_test handplan-controller)
  asan_labels='geometry|planner|sil|c_api'
  if [ "${HANDPLAN_SANITIZE_ALL:-0}" = "1" ]; then asan_targets=(); asan_labels='.'; fi
  cmake -S . -B build-asan -G Ninja -DHANDPLAN_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHANDPLAN_SANITIZE=ON -DHANDPLAN_BUILD_BENCHMARKS=OFF
  cmake --build build-asan -j "$jobs" "${asan_targets[@]}"
  HANDPLAN_SWEEP_COUNT=${HANDPLAN_ASAN_SWEEP_COUNT:-10} \
    ctest --test-dir build-asan --output-on-failure -j "$jobs" -L "$asan_labels"
fi
if [ "${HANDPLAN_SKIP_CROSS:-0}" != "1" ]; then
  echo "== cross builds: aarch64 + armhf suites under qemu-user, Cortex-M7 image on mps2-an500"
  # The emulated suites run reduced seeded sweeps, 3 cases or seeds per sweep
  # (qemu-user runs the planner ~57 times slower than the host); the firmware step
  # reuses the release build's host tools.
  HANDPLAN_HOST_BUILD=build HANDPLAN_CROSS_JOBS="$jobs" \
    HANDPLAN_CROSS_SWEEP_COUNT=${HANDPLAN_CROSS_SWEEP_COUNT:-3} \
    bash tools/cross/run_cross.sh ${HANDPLAN_CROSS_STEPS:-install aarch64 armhf firmware}
fi
