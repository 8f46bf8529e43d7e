#!/usr/bin/env bash
# Installs the current build into a temporary prefix, then builds and runs a
# tiny consumer against it twice: through find_package(Lamina) and through
# pkg-config (lamina.pc).
# usage: install_test.sh BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR [CXX]
set -euo pipefail
build=$1 consumer=$2 work=$3 cxx=${4:-c++}
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

echo "== cmake --install into $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
test -x "$prefix/bin/lamina" || { echo "FAIL: lamina CLI not installed"; exit 1; }
config=$(find "$prefix" -name LaminaConfig.cmake | head -1)
test -n "$config" || { echo "FAIL: LaminaConfig.cmake not installed"; exit 1; }
test -f "$prefix/include/lamina/mesh/mesh.hpp" || { echo "FAIL: headers not installed"; exit 1; }
pc=$(find "$prefix" -name lamina.pc | head -1)
test -n "$pc" || { echo "FAIL: lamina.pc not installed"; exit 1; }

echo "== find_package(Lamina)"
cmake -S "$consumer" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; echo "FAIL: consumer configure"; exit 1; }
cmake --build "$work/cmake-build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; echo "FAIL: consumer build"; exit 1; }
"$work/cmake-build/consumer" "$work/box-cmake.msh" || { echo "FAIL: consumer (CMake) returned $?"; exit 1; }

echo "== pkg-config lamina"
PKG_CONFIG_PATH=$(dirname "$pc")${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}
export PKG_CONFIG_PATH
flags=$(pkg-config --cflags --libs lamina)
echo "flags: $flags"
# shellcheck disable=SC2086
"$cxx" -o "$work/consumer-pc" "$consumer/main.cpp" $flags \
  || { echo "FAIL: consumer build with pkg-config flags"; exit 1; }
"$work/consumer-pc" "$work/box-pc.msh" || { echo "FAIL: consumer (pkg-config) returned $?"; exit 1; }
echo "install test passed"
