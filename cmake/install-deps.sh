#!/usr/bin/env bash
# Idempotent setup: installs the Debian packages carepath builds against, if any are missing.
# Runs non-interactively (apt-get, as root or through sudo); does nothing when all are present.
# Usage: cmake/install-deps.sh [--sanitizers]
set -euo pipefail

packages=(
  cmake make g++ pkg-config
  libeigen3-dev libsuitesparse-dev zlib1g-dev
  libfmt-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  librandom123-dev librsvg2-bin libgmp-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)
# --sanitizers: also clang and its runtimes, for the fuzz and tsan presets (.ci/run, docs/reliability.md).
if [ "${1:-}" = "--sanitizers" ]; then
  packages+=(clang libclang-rt-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "carepath setup: installing missing Debian packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "carepath setup: not root and no sudo; please install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
