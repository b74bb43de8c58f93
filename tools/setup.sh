#!/usr/bin/env bash
# Installs, only when missing, every Debian package that handplan's build,
# tests and tools need, and the viewer's npm packages (three.js, and
# playwright-core for its browser test: tools/viewer/package-lock.json).
# Idempotent; uses nothing but Debian's packages and the npm registry.
#   tools/setup.sh              the host build, tests and tools
#   tools/setup.sh --browser    also Debian's chromium, for the viewer's browser test
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

packages=(
  cmake ninja-build g++ make pkg-config git
  libeigen3-dev libccd-dev doctest-dev
  nlohmann-json3-dev libcli11-dev libbenchmark-dev libqhull-dev
  libompl-dev  # optional for the build: handplan-ompl-bench (tools/ompl_bench/)
  pybind11-dev python3-dev python3-numpy  # optional: the Python module (tools/python/)
  clang libfuzzer-14-dev  # the ASan + UBSan build with the libFuzzer targets (tests/fuzz/)
  # optional for the build: handplan import-urdf / import-moveit (tools/import/)
  liburdfdom-dev libtinyxml2-dev libyaml-cpp-dev
)
if [ "${1:-}" = "--browser" ]; then
  packages+=(chromium)  # the viewer's browser test (tests/viewer/)
fi
# Node.js and npm for the viewer's packages: Debian's, unless the machine has its own.
if ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's npm packages, pinned by the lock file; installed again only
# when the lock file changed since the last install.
viewer="$here/tools/viewer"
stamp="$viewer/node_modules/.handplan-lock"
if ! cmp -s "$viewer/package-lock.json" "$stamp" 2>/dev/null; then
  echo "setup: npm ci in tools/viewer (three.js, playwright-core)"
  (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$viewer/package-lock.json" "$stamp"
else
  echo "setup: tools/viewer's npm packages present"
fi
