#!/usr/bin/env bash
# Installs what is missing, configures, builds and runs the whole test suite.
#   ZEROG_BUILD_DIR  build folder (default: build)
#   ZEROG_WERROR     ON: warnings are errors
#   ZEROG_SANITIZE   ON: AddressSanitizer + UndefinedBehaviorSanitizer build
set -euo pipefail
cd "$(dirname "$0")/.."
build="${ZEROG_BUILD_DIR:-build}"
scripts/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DZEROG_WERROR="${ZEROG_WERROR:-OFF}" -DZEROG_SANITIZE="${ZEROG_SANITIZE:-OFF}"
cmake --build "$build" -j2
ctest --test-dir "$build" --output-on-failure -j2
