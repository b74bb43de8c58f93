#!/usr/bin/env bash
# Installs, only when missing, every Debian package that handplan's build,
# tests and tools need. Idempotent; uses nothing but Debian's packages.
#   tools/setup.sh            the host build, tests and tools
set -euo pipefail

packages=(
  cmake ninja-build g++ make pkg-config git
  libeigen3-dev libccd-dev doctest-dev
  nlohmann-json3-dev libcli11-dev libbenchmark-dev libqhull-dev
  libompl-dev  # optional for the build: handplan-ompl-bench (tools/ompl_bench/)
  clang libfuzzer-14-dev  # the ASan + UBSan build with the libFuzzer targets (tests/fuzz/)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
