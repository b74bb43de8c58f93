#!/usr/bin/env bash
# Builds tools/vamp/vamp_mbm.cc (VAMP's RRT-Connect on handplan scenarios)
# against local copies of VAMP's public source and of its pinned dependencies
# (nigh, pdqsort, SIMDxorshift), then runs the MotionBenchMaker comparison:
# tools/mbm/run_mbm.sh with VAMP beside handplan on the same imported problems,
# every path of both validated by `handplan validate` at 1/1024 rad. Outside
# CI; nothing of VAMP is copied into this repository.
#
#   tools/vamp/build_and_run_vamp.sh --vamp DIR --nigh DIR --pdqsort DIR --simdxorshift DIR \
#       [--build BUILD] [--out OUT] [SETS...]
#
# VAMP's own CMake fetches CPM.cmake and the three packages from the network,
# which these machines lack; VAMP's C++ planner is header-only apart from
# SIMDxorshift's two C files, so the driver is compiled directly (g++, -O3
# -march=native, as VAMP builds for its host) with the copies' include
# folders. Pinned versions (VAMP's cmake/Dependencies.cmake): nigh
# 97130999440647c204e0265d05a997dbd8da4e70, pdqsort
# b1ef26a55cdb60d236a5cb199c4234c704f46726, SIMDxorshift
# 857c1a01df53cf1ee1ae8db3238f0ef42ef8e490; VAMP itself as shipped with the
# shared data, f6de6a72e0725ba08e0829f0a34261a3f465aed7.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
vamp= nigh= pdqsort= simdxorshift= build=$here/build out=
sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --vamp) vamp=$2; shift 2 ;;
    --nigh) nigh=$2; shift 2 ;;
    --pdqsort) pdqsort=$2; shift 2 ;;
    --simdxorshift) simdxorshift=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -*) echo "build_and_run_vamp: unknown option $1" >&2; exit 2 ;;
    *) sets+=("$1"); shift ;;
  esac
done
[ -f "$vamp/src/impl/vamp/planning/rrtc.hh" ] || { echo "build_and_run_vamp: --vamp: no VAMP source at '$vamp'" >&2; exit 2; }
[ -d "$nigh/src/nigh" ] || { echo "build_and_run_vamp: --nigh: no nigh source at '$nigh'" >&2; exit 2; }
[ -f "$pdqsort/pdqsort.h" ] || { echo "build_and_run_vamp: --pdqsort: no pdqsort.h in '$pdqsort'" >&2; exit 2; }
[ -f "$simdxorshift/src/simdxorshift128plus.c" ] || { echo "build_and_run_vamp: --simdxorshift: no source at '$simdxorshift'" >&2; exit 2; }
out=${out:-$build/mbm-vamp}
mkdir -p "$out"
bin=$out/vamp_mbm
if [ ! -x "$bin" ] || [ "$here/tools/vamp/vamp_mbm.cc" -nt "$bin" ]; then
  g++ -std=c++17 -O3 -march=native -DNDEBUG -w \
    -I "$vamp/src/impl" -I "$nigh/src" -I "$pdqsort" -I "$simdxorshift/include" -I /usr/include/eigen3 \
    "$here/tools/vamp/vamp_mbm.cc" "$simdxorshift/src/simdxorshift128plus.c" "$simdxorshift/src/xorshift128plus.c" \
    -o "$bin"
fi
VAMP_MBM=$bin "$here/tools/mbm/run_mbm.sh" "$build" "$out" "${sets[@]}"
