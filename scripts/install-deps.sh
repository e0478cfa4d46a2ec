#!/usr/bin/env bash
# The one list of what motion needs, as Debian 12 packages.
# Used by the README, .ci/run and the Dockerfile's build stage. prometheus (promtool and the
# server), curl and python3-yaml are for the deployment tests in tests/deploy/; python3-pip,
# -setuptools, -venv, -grpcio, -protobuf and -numpy install and run clients/python; clang and
# libclang-rt-14-dev (libFuzzer, the sanitizer runtimes) for scripts/fuzz.sh; blender (with
# python3-numpy, which its glTF importer needs) imports the character animations in
# tests/exchange/, and nodejs + npm run the Khronos glTF validator there (tests/gltf_validator,
# `npm ci` below from its package-lock.json); ccache serves
# rebuilds of unchanged sources (CMakeLists.txt, MOTION_CCACHE).
#   scripts/install-deps.sh          build + test dependencies
#   scripts/install-deps.sh --bench  also python3-torch (the PyTorch peer for bench/)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libopenblas-pthread-dev
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev
  prometheus-cpp-dev libcpp-httplib-dev
  nlohmann-json3-dev libcli11-dev
  libcairo2-dev libgif-dev fonts-dejavu-core
  blender nodejs npm
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format ccache
  clang libclang-rt-14-dev
  prometheus curl python3 python3-yaml
  python3-pip python3-setuptools python3-venv python3-grpcio python3-protobuf python3-numpy
  openssl
)
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(python3 python3-torch)
fi

# The glTF validator of tests/exchange/, pinned by tests/gltf_validator/package-lock.json.
install_gltf_validator() {
  local dir
  dir="$(dirname "${BASH_SOURCE[0]}")/../tests/gltf_validator"
  # Not in a checkout (the Dockerfile copies this script alone): nothing to install.
  [[ -f $dir/package-lock.json ]] || return 0
  [[ -d $dir/node_modules/gltf-validator ]] && return 0
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  install_gltf_validator
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[[ $(id -u) -eq 0 ]] || SUDO=sudo
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
install_gltf_validator
