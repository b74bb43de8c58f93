# Cross build for 32-bit ARM Linux controllers (ARMv7-A, hard float), tests
# run under qemu-arm. Needs Debian's g++-arm-linux-gnueabihf,
# libccd-dev:armhf and qemu-user (tools/cross/run_cross.sh installs them).
#   cmake -S . -B build-cross-armhf -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-linux-gnueabihf.cmake
set(CMAKE_SYSTEM_PROCESSOR arm)
set(HANDPLAN_CROSS_TRIPLE arm-linux-gnueabihf)
set(HANDPLAN_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
