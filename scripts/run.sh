#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: installs the dependencies,
# builds the `release` preset and runs it. Until the gRPC service exists
# (issue 6) the main job is the engine demo, a small training run that prints
# a falling loss. Arguments go to the demo: --epochs N --threads N --seed N.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --target motion-demo
exec build/release/tools/motion-demo "$@"
