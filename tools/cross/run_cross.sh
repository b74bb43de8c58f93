#!/usr/bin/env bash
# The cross builds and their runs (docs/CROSS.md):
#   install   Debian's packages the cross builds need, only when missing: the
#             arm64/armhf foreign architectures, the cross compilers, multiarch
#             libccd-dev and libc6-dev, qemu-user, qemu-system-arm, the
#             arm-none-eabi toolchain with newlib, dpkg-dev; deb-src entries
#             when the image has none (for libccd's source package)
#   aarch64   configure with cmake/toolchains/aarch64-linux-gnu.cmake, build the
#             doctest suites, run them all under qemu-aarch64 (ctest)
#   armhf     the same with arm-linux-gnueabihf.cmake under qemu-arm
#   firmware  libccd for the Cortex-M7 from Debian's source package (double
#             precision, tools/cross/build_libccd_cm7.sh), the mps2-an500 images
#             of scenarios 1 and 2 and the mock-free STM32H743 size check
#             (cortex-m7.cmake, the MCU capacity profile; its configure runs the
#             no-heap link check), a run of each planner image on
#             qemu-system-arm -machine mps2-an500 -icount shift=0, the host's
#             `handplan validate` on the path it printed, a value-by-value
#             comparison with the host's `handplan plan --json`, and the libm
#             probe image (newlib's sin/cos/pow against the host's libm)
#
#   tools/cross/run_cross.sh                  all of them, in that order
#   tools/cross/run_cross.sh install firmware only those steps
# The Linux steps also compare the target's own `handplan plan` of scenario 1
# with the host's (reported, not a failure).
# Environment:
#   HANDPLAN_CROSS_JOBS         build and ctest jobs (default: nproc)
#   HANDPLAN_CROSS_SWEEP_COUNT  HANDPLAN_SWEEP_COUNT for the emulated suites (default 3:
#                               qemu-user runs the planner ~57 times slower than the host, docs/CROSS.md)
#   HANDPLAN_HOST_BUILD         the host build holding the handplan CLI and tools/cross
#                               (default: build; configured and built as needed, only
#                               the targets used here)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
jobs=${HANDPLAN_CROSS_JOBS:-$(nproc)}
sweep=${HANDPLAN_CROSS_SWEEP_COUNT:-3}
host_build=${HANDPLAN_HOST_BUILD:-build}
case "$host_build" in /*) ;; *) host_build=$root/$host_build ;; esac

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

# A step's start, with the wall time so far and the CPU time of everything run
# (user + system, this shell's children; on a loaded machine it tells more).
# (`times` must run in this shell, not in a pipeline's subshell.)
times_file=$(mktemp)
trap 'rm -f "$times_file"' EXIT
stamp() {
  local cpu
  times >"$times_file"
  cpu=$(tail -n 1 "$times_file" | awk '{ split($1, u, /[ms]/); split($2, s, /[ms]/); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }')
  echo "== cross: $* ($(date +%H:%M:%S), ${SECONDS}s since start, ${cpu}s CPU)"
}

# ---- install -----------------------------------------------------------------
packages=(
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf
  libc6-dev:arm64 libc6-dev:armhf libccd-dev:arm64 libccd-dev:armhf
  qemu-user qemu-system-arm
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  dpkg-dev
)

have_deb_src() {
  grep -rqsE '^Types:.*deb-src' /etc/apt/sources.list.d/ 2>/dev/null ||
    grep -qsE '^deb-src ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null
}

# deb-src twins of the image's own Debian entries: the deb822 file that stock
# Debian images carry, else the one-line sources.list.
add_deb_src() {
  local deb822=/etc/apt/sources.list.d/debian.sources
  if [ -f "$deb822" ]; then
    sed -e 's/^Types:[[:space:]]*deb[[:space:]]*$/Types: deb-src/' "$deb822" |
      "${sudo_cmd[@]}" tee /etc/apt/sources.list.d/handplan-deb-src.sources >/dev/null
  elif [ -f /etc/apt/sources.list ]; then
    sed -n -e 's/^deb /deb-src /p' /etc/apt/sources.list |
      "${sudo_cmd[@]}" tee /etc/apt/sources.list.d/handplan-deb-src.list >/dev/null
  else
    echo "cross: no Debian apt sources found to derive deb-src entries from" >&2
    return 1
  fi
  echo "cross: added deb-src entries for the image's Debian sources"
}

step_install() {
  stamp "install"
  tools/setup.sh
  local need_update=0 arch
  for arch in arm64 armhf; do
    if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
      "${sudo_cmd[@]}" dpkg --add-architecture "$arch"
      need_update=1
    fi
  done
  if ! have_deb_src; then
    add_deb_src
    need_update=1
  fi
  local missing=() p
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
  done
  export DEBIAN_FRONTEND=noninteractive
  if [ "$need_update" = 1 ] || [ ${#missing[@]} -gt 0 ]; then
    "${sudo_cmd[@]}" apt-get update -qq
  fi
  if [ ${#missing[@]} -gt 0 ]; then
    echo "cross: installing ${missing[*]}"
    "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "cross: all ${#packages[@]} packages present"
  fi
}

# ---- Linux targets under qemu-user ---------------------------------------------
step_linux() {
  local name=$1 triple=$2 qemu=$3 dir=build-cross-$1
  stamp "$name: configure + build ($triple)"
  cmake -S . -B "$dir" -G Ninja -DHANDPLAN_WERROR=ON -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/$triple.cmake" >/dev/null
  # Every target: ctest also runs programs that are not doctest suites (the C
  # API test, the controller's default run).
  cmake --build "$dir" -j "$jobs"
  stamp "$name: ctest under qemu (HANDPLAN_SWEEP_COUNT=$sweep)"
  HANDPLAN_SWEEP_COUNT=$sweep ctest --test-dir "$dir" --output-on-failure -j "$jobs"
  # For the record: the target's own plan of scenario 1 against the host's
  # (same seed); a difference is reported, not a failure.
  if [ -x "$host_build/tools/handplan" ] && [ -x "$host_build/tools/cross/handplan_result_diff" ]; then
    local scenario=config/scenarios/iros09-scenario1.json
    "$qemu" -L "/usr/$triple" "$dir/tools/handplan" plan "$scenario" --json >"$dir/plan-result.json"
    "$host_build/tools/handplan" plan "$scenario" --json >"$dir/host-result.json"
    echo "cross: $name's handplan plan vs the host's (same seed):"
    "$host_build/tools/cross/handplan_result_diff" "$dir/host-result.json" "$dir/plan-result.json" || true
  fi
}

# ---- the Cortex-M7 image on mps2-an500 -----------------------------------------
host_tools() {
  if [ ! -f "$host_build/CMakeCache.txt" ]; then
    cmake -S . -B "$host_build" -G Ninja -DHANDPLAN_WERROR=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$host_build" -j "$jobs" --target handplan handplan_embed_scenario handplan_result_diff \
    handplan_libm_diff
}

# One run of an mps2-an500 image: the semihosting console goes to its own file
# (QEMU's own messages stay on stderr); returns the image's exit status.
run_image() {
  local elf=$1 console=$2
  rm -f "$console"
  timeout 900 qemu-system-arm -machine mps2-an500 -cpu cortex-m7 -display none -monitor none -serial null \
    -chardev file,id=semihost,path="$console" -semihosting-config enable=on,target=native,chardev=semihost \
    -icount shift=0 -kernel "$elf"
}

# One planner image's run on qemu and the host's checks of its path: the
# host's `handplan validate`, then a value-by-value comparison with the host's
# `handplan plan --json` (reported, not a failure).
run_planner_image() {
  local elf=$1 scenario=$2 out=$3
  shift 3  # the rest: the host plan's options (the image's planner)
  mkdir -p "$out"
  stamp "firmware: $(basename "$elf") on qemu-system-arm -machine mps2-an500 -icount shift=0"
  local rc=0
  run_image "$elf" "$out/console.txt" || rc=$?
  grep '^handplan-firmware:' "$out/console.txt" || true
  sed -n '/^----- BEGIN handplan-result -----$/,/^----- END handplan-result -----$/p' "$out/console.txt" |
    sed '1d;$d' >"$out/firmware-result.json"
  if [ "$rc" -ne 0 ]; then
    echo "cross: the firmware exited with $rc (0 = solved); its console:" >&2
    cat "$out/console.txt" >&2
    return 1
  fi
  stamp "firmware: host checks of the path $(basename "$elf") printed ($scenario)"
  "$host_build/tools/handplan" validate "$scenario" "$out/firmware-result.json"
  "$host_build/tools/handplan" plan "$scenario" --json "$@" >"$out/host-result.json"
  echo "cross: firmware vs host (handplan plan --json${*:+ $*}, same seed):"
  "$host_build/tools/cross/handplan_result_diff" "$out/host-result.json" "$out/firmware-result.json" || true
}

step_firmware() {
  local dir=build-cm7 out=build-cm7/run
  local boards=$dir/firmware_api/boards/mps2_an500
  stamp "firmware: libccd for the Cortex-M7 (Debian source package, double precision)"
  bash tools/cross/build_libccd_cm7.sh
  stamp "firmware: host tools ($host_build)"
  host_tools
  stamp "firmware: configure (no-heap link check) + build"
  cmake -S . -B "$dir" -G Ninja -DHANDPLAN_WERROR=ON -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/cortex-m7.cmake" \
    -DHANDPLAN_EMBED_SCENARIO="$host_build/tools/cross/handplan_embed_scenario" | grep -E 'no-heap' || true
  cmake --build "$dir" -j "$jobs"
  echo "cross: handplan_mps2_an500.elf"
  arm-none-eabi-size -A "$boards/handplan_mps2_an500.elf" | grep -E '^\.(text|data|bss|bss\.sil_mock|stack|vectors|init_array) '
  # The mock-free image linked for the STM32H743 (stm32h743.ld) is part of the
  # build above: its link fails the build when the image does not fit the part.
  echo "cross: handplan_stm32h743_size_check.elf (the mock-free image for the STM32H743's 512 KiB AXI SRAM):"
  arm-none-eabi-size -A "$boards/handplan_stm32h743_size_check.elf" | grep -E '^\.(text|data|bss|bss\.sil_mock|stack) '
  local used
  used=$(arm-none-eabi-size -A "$boards/handplan_stm32h743_size_check.elf" |
    awk '$1 == ".data" || $1 == ".bss" || $1 == ".stack" { s += $2 } END { print s }')
  echo "cross: mock-free RAM (.data + .bss + .stack) $used of 524288 B"
  echo "cross: handplan_mps2_an500_pmd.elf (FIND PATH's roadmap in the context)"
  arm-none-eabi-size -A "$boards/handplan_mps2_an500_pmd.elf" | grep -E '^\.(text|data|bss|bss\.sil_mock|stack) '

  run_planner_image "$boards/handplan_mps2_an500.elf" config/scenarios/iros09-scenario1.json "$out"
  run_planner_image "$boards/handplan_mps2_an500_scenario2.elf" config/scenarios/iros09-scenario2.json "$out/scenario2"
  # FIND PATH's figures beside the default planner's.
  run_planner_image "$boards/handplan_mps2_an500_pmd.elf" config/scenarios/iros09-scenario1.json "$out/pmd" --planner pmd
  run_planner_image "$boards/handplan_mps2_an500_scenario2_pmd.elf" config/scenarios/iros09-scenario2.json \
    "$out/scenario2-pmd" --planner pmd

  # Why they may differ: newlib's libm against the host's, on the functions the checks call.
  stamp "firmware: libm probe (newlib on the M7 vs the host's libm)"
  run_image "$boards/handplan_libm_probe.elf" "$out/libm-probe.txt"
  "$host_build/tools/cross/handplan_libm_diff" "$out/libm-probe.txt" || true
}

steps=("$@")
if [ ${#steps[@]} -eq 0 ]; then steps=(install aarch64 armhf firmware); fi
for s in "${steps[@]}"; do
  case "$s" in
    install) step_install ;;
    aarch64) step_linux aarch64 aarch64-linux-gnu qemu-aarch64 ;;
    armhf) step_linux armhf arm-linux-gnueabihf qemu-arm ;;
    firmware) step_firmware ;;
    *) echo "run_cross.sh: unknown step '$s' (install, aarch64, armhf, firmware)" >&2; exit 2 ;;
  esac
done
stamp "done"
