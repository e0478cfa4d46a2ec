#!/usr/bin/env bash
# The one list of what motion needs, as Debian 12 packages.
# Used by the README, .ci/run and the Dockerfile's build stage. prometheus (promtool and the
# server), curl and python3-yaml are for the deployment tests in tests/deploy/; python3-pip,
# -setuptools, -venv, -grpcio, -protobuf and -numpy install and run clients/python; clang and
# libclang-rt-14-dev (libFuzzer, the sanitizer runtimes) for scripts/fuzz.sh; blender (with
# python3-numpy, which its glTF importer needs) imports the character animations in
# tests/exchange/; Node.js and npm (Debian's nodejs and npm unless a Node.js with npm is already
# installed) run the Khronos glTF validator there and build and test the browser playground,
# whose npm packages (`npm ci` below, from each folder's package-lock.json) are three.js and
# playwright-core, driving Debian's chromium; ccache serves
# rebuilds of unchanged sources (CMakeLists.txt, MOTION_CCACHE). podman, runc, catatonit (a pod's
# infra process), debootstrap and haproxy build and run the service images for
# scripts/image-check.sh and scripts/replicas-check.sh.
#   scripts/install-deps.sh                build + test dependencies
#   scripts/install-deps.sh --bench        also python3-torch (the PyTorch peer for bench/)
#   scripts/install-deps.sh --image-check  also podman, runc, catatonit, debootstrap, haproxy
#   scripts/install-deps.sh --build-only   only what compiles motiond, motionctl and motion-lab
#                                          (the Dockerfile's build stage)
set -euo pipefail

build_packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libopenblas-pthread-dev
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev
  prometheus-cpp-dev libcpp-httplib-dev
  nlohmann-json3-dev libcli11-dev libsimdjson-dev
  libcairo2-dev libgif-dev fonts-dejavu-core
  ccache
)
test_packages=(
  blender chromium
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format
  clang libclang-rt-14-dev
  prometheus curl python3 python3-yaml
  python3-pip python3-setuptools python3-venv python3-grpcio python3-protobuf python3-numpy
  openssl
)
image_check_packages=(podman runc catatonit debootstrap haproxy curl)

with_tests=1 with_node=1 extra=()
for option in "$@"; do
  case $option in
    --bench) extra+=(python3 python3-torch) ;;
    --image-check) extra+=("${image_check_packages[@]}") ;;
    --build-only) with_tests=0 with_node=0 ;;
    *)
      echo "install-deps: unknown option '$option' (--bench, --image-check, --build-only)" >&2
      exit 2
      ;;
  esac
done
packages=("${build_packages[@]}" "${extra[@]}")
((with_tests == 0)) || packages+=("${test_packages[@]}")

# Node.js with npm: Debian's, unless one is installed (a nodejs package of another origin
# that carries npm conflicts with Debian's npm package).
((with_node == 0)) || command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

# The npm packages of the glTF validator (tests/gltf_validator) and of the playground
# (clients/playground), pinned by their package-lock.json files.
install_npm_packages() {
  local root dir
  root="$(dirname "${BASH_SOURCE[0]}")/.."
  for dir in "$root/tests/gltf_validator" "$root/clients/playground"; do
    # Not in a checkout (the Dockerfile copies this script alone): nothing to install.
    [[ -f $dir/package-lock.json ]] || continue
    if [[ -d $dir/node_modules ]] && [[ $dir/node_modules/.package-lock.json -nt $dir/package-lock.json ]]; then
      continue
    fi
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  done
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  ((with_node == 0)) || install_npm_packages
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[[ $(id -u) -eq 0 ]] || SUDO=sudo
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
((with_node == 0)) || install_npm_packages
