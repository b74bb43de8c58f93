# Shared part of the Linux cross toolchains (included by aarch64-linux-gnu.cmake
# and arm-linux-gnueabihf.cmake, which set HANDPLAN_CROSS_TRIPLE and
# HANDPLAN_CROSS_QEMU first).
#
# Debian's cross compilers (g++-<triple>) with the target's libraries from
# Debian's multiarch packages (libccd-dev:arm64 / :armhf install into
# /usr/lib/<triple>, which the cross compiler and CMake's find_package search
# by themselves); the header-only dependencies (Eigen, doctest, nlohmann-json,
# CLI11) are architecture-independent packages under /usr/include and
# /usr/share. ctest runs the target binaries through qemu-user:
# CMAKE_CROSSCOMPILING_EMULATOR, with -L pointing at the cross libc's sysroot
# so the target's dynamic loader is found.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${HANDPLAN_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${HANDPLAN_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${HANDPLAN_CROSS_TRIPLE})
set(CMAKE_CROSSCOMPILING_EMULATOR ${HANDPLAN_CROSS_QEMU} -L /usr/${HANDPLAN_CROSS_TRIPLE})
# The cross GCC 12 at -O3 (armhf's, as arm-none-eabi's) reports fully assigned
# Eigen temporaries (pmd_model.cpp's Gram matrix) as maybe uninitialized: a
# visible warning, not a build failure.
set(CMAKE_CXX_FLAGS_INIT "-Wno-error=maybe-uninitialized")

# Programs (code generators, ...) are the host's; libraries and packages are
# searched in the normal prefixes, where multiarch keeps each architecture in
# its own lib/<triple> folder.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
