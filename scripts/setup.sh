#!/usr/bin/env bash
# Set-up for Lamina on Debian bookworm, as root: installs the missing Debian
# packages (quiet and idempotent: nothing is installed or printed when all are
# present), then configures and builds into build/.
#
# Environment:
#   LAMINA_BUILD_DIR   build directory (default: build)
#   LAMINA_BUILD_TYPE  CMAKE_BUILD_TYPE (default: Release)
#   LAMINA_CMAKE_ARGS  extra configure arguments, e.g. "-DLAMINA_WERROR=ON"
# Extra command-line arguments are passed to the configure step too.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  petsc-dev libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
  libeigen3-dev libgtest-dev libbenchmark-dev
  gmsh python3 python3-h5py
  libgmp-dev libmpfr-dev libboost-dev libcgal-dev
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev libocct-data-exchange-dev
  libtbb-dev
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing packages (${missing[*]}); run as root to install them" >&2
    exit 1
  fi
  echo "setup.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq > /dev/null
  apt-get install -y -qq "${missing[@]}" > /dev/null
fi

build_dir=${LAMINA_BUILD_DIR:-build}
mkdir -p "$build_dir"
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${LAMINA_BUILD_TYPE:-Release}" ${LAMINA_CMAKE_ARGS:-} "$@" \
  > "$build_dir/setup-configure.log" 2>&1 || { cat "$build_dir/setup-configure.log"; echo "setup.sh: configure failed" >&2; exit 1; }
cmake --build "$build_dir" -j"$(nproc)" > "$build_dir/setup-build.log" 2>&1 \
  || { tail -60 "$build_dir/setup-build.log"; echo "setup.sh: build failed (full log: $build_dir/setup-build.log)" >&2; exit 1; }
