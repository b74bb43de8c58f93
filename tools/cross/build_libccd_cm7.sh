#!/usr/bin/env bash
# Builds libccd for the Cortex-M7 (static, DOUBLE precision, -ffp-contract=off)
# from Debian's libccd source package, with libccd's own CMake and the
# project's cortex-m7 toolchain file, into third_party/ (git-ignored):
#   third_party/src/libccd-<version>/   the unpacked source package (apt-get source)
#   third_party/build-libccd-cm7/       its build
#   third_party/cortex-m7/              the install prefix cortex-m7.cmake points at
# Idempotent: an existing install is kept. Needs deb-src entries
# (tools/cross/run_cross.sh adds them when missing) and dpkg-dev.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
tp=$root/third_party
prefix=$tp/cortex-m7

if [ -f "$prefix/lib/libccd.a" ] && grep -q '^#define CCD_DOUBLE' "$prefix/include/ccd/config.h" 2>/dev/null; then
  echo "libccd (cortex-m7, double): present in $prefix"
  exit 0
fi

mkdir -p "$tp/src"
src=$(find "$tp/src" -maxdepth 1 -type d -name 'libccd-*' | sort | tail -n 1)
if [ -z "$src" ]; then
  echo "libccd: apt-get source libccd into $tp/src"
  (cd "$tp/src" && apt-get source -qq libccd)
  src=$(find "$tp/src" -maxdepth 1 -type d -name 'libccd-*' | sort | tail -n 1)
fi
[ -n "$src" ] || { echo "libccd: no source folder after apt-get source" >&2; exit 1; }

# LIBM_LIBRARY:STRING=m: libccd's CMake looks libm up with find_library, which knows
# nothing of the toolchain's multilib folders; the linker finds -lm itself
# (typed STRING: an untyped relative value would be turned into a path).
cmake -S "$src" -B "$tp/build-libccd-cm7" -G Ninja \
  -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/cortex-m7.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF -DBUILD_TESTING=OFF \
  -DENABLE_DOUBLE_PRECISION=ON -DLIBM_LIBRARY:STRING=m -DHANDPLAN_BUILDING_LIBCCD=ON \
  -DCMAKE_INSTALL_PREFIX="$prefix" >/dev/null
cmake --build "$tp/build-libccd-cm7" -j 1
cmake --install "$tp/build-libccd-cm7" >/dev/null
grep -q '^#define CCD_DOUBLE' "$prefix/include/ccd/config.h" ||
  { echo "libccd: $prefix/include/ccd/config.h is not double precision" >&2; exit 1; }
echo "libccd (cortex-m7, double): installed in $prefix"
