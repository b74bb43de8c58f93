# Cross build for 32-bit ARM Linux controllers (ARMv7-A, hard float), tests
# run under qemu-arm. Needs Debian's g++-arm-linux-gnueabihf,
# libccd-dev:armhf and qemu-user (tools/cross/run_cross.sh installs them).
#   cmake -S . -B build-cross-armhf -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-linux-gnueabihf.cmake
set(CMAKE_SYSTEM_PROCESSOR arm)
set(HANDPLAN_CROSS_TRIPLE arm-linux-gnueabihf)
set(HANDPLAN_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
# 64-bit file offsets and inode numbers: without them glibc's 32-bit readdir()
# fails with EOVERFLOW where the host's file system hands out 64-bit directory
# offsets (measured under qemu-arm here: 0 entries and errno 75 without the
# flag, all 11 with it; the scene tests' directory listing came back empty).
string(APPEND CMAKE_C_FLAGS_INIT " -D_FILE_OFFSET_BITS=64")
string(APPEND CMAKE_CXX_FLAGS_INIT " -D_FILE_OFFSET_BITS=64")
