#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: installs the
# dependencies, configures and builds a preset (default `ci`: Release with
# -Werror, as CI builds it) and runs every test registered with ctest.
#   scripts/test.sh [PRESET]     PRESET: ci (default), release, debug or asan
# .ci/run runs exactly this command.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
preset="${1:-ci}"
source scripts/find-shared.sh

scripts/install-deps.sh
cmake --preset "$preset"
cmake --build --preset "$preset"
ctest --preset "$preset"
