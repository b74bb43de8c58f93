# Cross build for 64-bit ARM Linux controllers (aarch64), tests run under
# qemu-aarch64. Needs Debian's g++-aarch64-linux-gnu, libccd-dev:arm64 and
# qemu-user (tools/cross/run_cross.sh installs them).
#   cmake -S . -B build-cross-aarch64 -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(HANDPLAN_CROSS_TRIPLE aarch64-linux-gnu)
set(HANDPLAN_CROSS_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
