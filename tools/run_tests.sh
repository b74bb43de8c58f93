#!/usr/bin/env bash
# Sets up, builds and runs every test (what CI runs, .ci/run):
#   1. the release build (-Werror) and every suite (ctest), the viewer's test
#      in Debian's headless chromium and the Python module's tests among them;
#   2. the core's suites again under AddressSanitizer + UndefinedBehaviorSanitizer, in a
#      clang build that also holds the libFuzzer targets and the random sweep;
#   2b. hostile input (docs/FUZZING.md): every fuzz target's seeds and regression inputs,
#      then each target fuzzed for a fixed time, and a slice of the random sweep, in that
#      same ASan + UBSan build;
#   3. the cross builds (tools/cross/run_cross.sh, docs/CROSS.md): every suite
#      for aarch64 and armhf Linux under qemu-user, and the Cortex-M7 firmware
#      image (no-heap link check, run on qemu-system-arm mps2-an500, its path
#      validated on the host).
# Environment:
#   HANDPLAN_SKIP_SANITIZE=1     without steps 2 and 2b
#   HANDPLAN_SKIP_FUZZ=1         without step 2b
#   HANDPLAN_FUZZ_SECONDS (default 15): the fuzzing time per target in step 2b
#   HANDPLAN_SWEEP_QUERIES (default 300), HANDPLAN_SWEEP_SECONDS (default 90): the sweep slice
#   HANDPLAN_SANITIZE_ALL=1      step 2 builds and runs every suite, not only the core's
#   HANDPLAN_SKIP_CROSS=1        without step 3
#   HANDPLAN_CROSS_STEPS="install armhf firmware"   only those cross steps
#   HANDPLAN_ASAN_ISA=auto|avx512|avx2|portable  step 2's vector lanes (auto: the widest the CPU has)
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

# Each part prints its wall time.
part_start=0
part() { part_start=$(date +%s); echo "== $1"; }
part_end() { echo "== $1: $(( $(date +%s) - part_start )) s"; }

part "release build + tests"
build_and_test build -DCMAKE_BUILD_TYPE=Release
part_end "release build + tests"
if [ "${HANDPLAN_SKIP_SANITIZE:-0}" != "1" ]; then
  part "ASan + UBSan build + tests (the core's suites; clang, with the fuzz targets)"
  # The sanitizer build runs the suites of the core -- geometry, planner, SIL
  # (HAL, mock, firmware API), the C API and the controller process -- with
  # reduced seeded sweeps (the sanitizers slow the planner about tenfold): 10
  # cases or seeds per sweep. The host tools' suite (CLI, scenes, fitting,
  # scaling) runs in the release build and under both emulators; with
  # HANDPLAN_SANITIZE_ALL=1 it runs here too.
  # One clang build serves the sanitizer suites, the libFuzzer targets and
  # the random sweep (HANDPLAN_FUZZ implies HANDPLAN_SANITIZE).
  fuzz_targets=(fuzz_scenario fuzz_robot fuzz_geometry fuzz_pmd fuzz_limits fuzz_result fuzz_validate
                fuzz_c_api handplan-sweep)
  asan_targets=(--target handplan_tests_geometry handplan_tests_planner handplan_tests_sil
                handplan_c_api_test handplan-controller)
  if [ "${HANDPLAN_SKIP_FUZZ:-0}" != "1" ]; then asan_targets+=("${fuzz_targets[@]}"); fi
  asan_labels='geometry|planner|sil|c_api'
  if [ "${HANDPLAN_SANITIZE_ALL:-0}" = "1" ]; then asan_targets=(); asan_labels='.'; fi
  # This build takes the widest lanes the CPU has (HANDPLAN_HOST_ISA=avx512
  # with AVX-512F, else avx2 with AVX2), so that the sanitizers and the
  # verdict sweeps cover a wide path too and its build stays compiled; the
  # release build keeps the portable SSE2 lanes, which the plan pins hold for.
  asan_isa=""
  case "${HANDPLAN_ASAN_ISA:-auto}" in
    auto)
      if grep -qw avx512f /proc/cpuinfo 2>/dev/null; then asan_isa=avx512
      elif grep -qw avx2 /proc/cpuinfo 2>/dev/null; then asan_isa=avx2; fi ;;
    avx512|avx2) asan_isa=$HANDPLAN_ASAN_ISA ;;
    portable) ;;
    *) echo "run_tests: HANDPLAN_ASAN_ISA must be auto, avx512, avx2 or portable, not '$HANDPLAN_ASAN_ISA'" >&2; exit 2 ;;
  esac
  echo "sanitizer build's vector ISA: ${asan_isa:-portable (SSE2)}"
  cmake -S . -B build-asan -G Ninja -DHANDPLAN_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DHANDPLAN_FUZZ=ON -DHANDPLAN_BUILD_BENCHMARKS=OFF -DHANDPLAN_HOST_ISA="$asan_isa"
  cmake --build build-asan -j "$jobs" "${asan_targets[@]}"
  HANDPLAN_SWEEP_COUNT=${HANDPLAN_ASAN_SWEEP_COUNT:-10} \
    ctest --test-dir build-asan --output-on-failure -j "$jobs" -L "$asan_labels"
  part_end "ASan + UBSan build + tests"
  if [ "${HANDPLAN_SKIP_FUZZ:-0}" != "1" ]; then
    part "hostile input: fuzz targets (seeds, regressions, ${HANDPLAN_FUZZ_SECONDS:-15} s each) + sweep slice"
    bash tests/fuzz/run_fuzz.sh build-asan 0
    bash tests/fuzz/run_fuzz.sh build-asan "${HANDPLAN_FUZZ_SECONDS:-15}"
    # A slice of the random sweep: every planner under a check budget, every
    # path validated densely; the time cap keeps the step bounded.
    build-asan/tools/sweep/handplan-sweep --queries "${HANDPLAN_SWEEP_QUERIES:-300}" --seed 1 \
      --max-checks 1500 --time-limit "${HANDPLAN_SWEEP_SECONDS:-90}"
    part_end "hostile input"
  fi
fi
if [ "${HANDPLAN_SKIP_CROSS:-0}" != "1" ]; then
  part "cross builds: aarch64 + armhf suites under qemu-user, Cortex-M7 image on mps2-an500"
  # The emulated suites run reduced seeded sweeps, 3 cases or seeds per sweep
  # (qemu-user runs the planner ~57 times slower than the host); the firmware step
  # reuses the release build's host tools.
  HANDPLAN_HOST_BUILD=build HANDPLAN_CROSS_JOBS="$jobs" \
    HANDPLAN_CROSS_SWEEP_COUNT=${HANDPLAN_CROSS_SWEEP_COUNT:-3} \
    bash tools/cross/run_cross.sh ${HANDPLAN_CROSS_STEPS:-install aarch64 armhf firmware}
  part_end "cross builds"
fi
