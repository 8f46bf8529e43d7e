#!/usr/bin/env bash
# All set-up (packages, configure with -DLAMINA_WERROR=ON, build), then every
# test: ctest (unit, MPI, CLI and install-consumer tests).
set -euo pipefail
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
LAMINA_CMAKE_ARGS="-DLAMINA_WERROR=ON ${LAMINA_CMAKE_ARGS:-}" bash scripts/setup.sh "$@"
ctest --test-dir "${LAMINA_BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
