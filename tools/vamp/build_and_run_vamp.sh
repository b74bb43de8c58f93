#!/usr/bin/env bash
# Builds VAMP (KavrakiLab/vamp, the planner of the MotionBenchMaker figures in
# ../shared/data/README-robots-and-benchmarks.md) from local copies of its
# public source and of the dependencies its CMake fetches with CPM (nigh,
# pdqsort, SIMDxorshift; nanobind for the Python bindings its MotionBenchMaker
# evaluation uses), with no network: each CPM package is pointed at its local
# folder (CPM_<name>_SOURCE) and CPM.cmake itself at a local file. Nothing of
# VAMP is copied into this repository. Outside CI; a benchmark aid.
#
#   tools/vamp/build_and_run_vamp.sh --vamp DIR --nigh DIR --pdqsort DIR \
#       --simdxorshift DIR --nanobind DIR --cpm CPM.cmake [--build DIR] [--sets "box bookshelf_small table_pick"]
#
# Then it runs VAMP's own MotionBenchMaker evaluation (RRT-Connect, its
# defaults) on the Panda sets, one core, and prints its per-set table; the
# handplan side of the same problems is tools/mbm/run_mbm.sh. The ratio of the
# two per-set medians is the exact comparison docs/BENCHMARKS.md asks for.
#
# Status: written against VAMP's public CMake (CPMAddPackage of
# gh:kavrakilab/nigh, gh:orlp/pdqsort, gh:lemire/SIMDxorshift, gh:wjakob/nanobind);
# not run on this project's machines, which have neither VAMP's source nor its
# dependencies (their network reaches Debian's and npm's registries only).
set -euo pipefail
vamp= nigh= pdqsort= simdxorshift= nanobind= cpm= build= sets="box bookshelf_small table_pick"
while [ $# -gt 0 ]; do
  case "$1" in
    --vamp) vamp=$2; shift 2 ;;
    --nigh) nigh=$2; shift 2 ;;
    --pdqsort) pdqsort=$2; shift 2 ;;
    --simdxorshift) simdxorshift=$2; shift 2 ;;
    --nanobind) nanobind=$2; shift 2 ;;
    --cpm) cpm=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --sets) sets=$2; shift 2 ;;
    *) echo "build_and_run_vamp: unknown argument $1" >&2; exit 2 ;;
  esac
done
for v in vamp nigh pdqsort simdxorshift nanobind cpm; do
  if [ -z "${!v}" ] || [ ! -e "${!v}" ]; then
    echo "build_and_run_vamp: --$v: give the local path (missing: '${!v}')" >&2
    exit 2
  fi
done
build=${build:-$vamp/build-handplan}
# Its build for the host, as the shared README's figures were made (-O3 -march=native).
cmake -S "$vamp" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="-O3 -march=native" \
  -DCPM_DOWNLOAD_LOCATION="$cpm" -DCPM_USE_LOCAL_PACKAGES=OFF \
  -DCPM_nigh_SOURCE="$nigh" -DCPM_pdqsort_SOURCE="$pdqsort" \
  -DCPM_SIMDxorshift_SOURCE="$simdxorshift" -DCPM_nanobind_SOURCE="$nanobind" \
  -DFETCHCONTENT_FULLY_DISCONNECTED=ON
cmake --build "$build" -j "$(nproc)"
# VAMP's Python package from that build, then its MotionBenchMaker script on one core.
export PYTHONPATH="$build:$vamp/src:${PYTHONPATH:-}"
for set in $sets; do
  taskset -c 0 python3 "$vamp/scripts/evaluate_mbm.py" --robot panda --planner rrtc --dataset "$set"
done
