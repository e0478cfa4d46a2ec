#!/usr/bin/env bash
# ctest DeployDockerfileLibs: the Dockerfile's runtime stages install exactly the Debian packages
# whose shared libraries the binaries load (ldd of the built binaries, mapped to packages with
# dpkg -S), so neither image misses a library nor carries extra ones:
#   motiond-runtime (the server image's packages)  = the packages of the SERVER binaries
#   motion-tools (installed on top of it)          = the packages of the TOOLS binaries beyond those
# libc6 comes with debian:bookworm-slim; sanitizer runtimes (ASan builds) are not shipped. The
# server image's motionctl (MOTION_CLIENT_RENDER=OFF) loads motionctl's libraries but the drawing
# ones (the motion-tools stage's), so those count for the server stage too;
# scripts/image-check.sh runs ldd on both inside the built image.
#   tests/deploy/dockerfile_libs.sh DOCKERFILE SERVER_BINARY... -- MOTIONCTL TOOLS_BINARY...
set -euo pipefail
DEPLOY_TEST=DeployDockerfileLibs
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
dockerfile=${1:?usage: dockerfile_libs.sh DOCKERFILE SERVER_BINARY... -- TOOLS_BINARY...}
shift
need ldd "Debian package libc-bin"
need dpkg "Debian's package manager"

# packages_of BINARY...: the Debian packages of every library the binaries load (the full
# closure, as ldd lists it), one a line, without libc6.
packages_of() {
  local bin out libs=() lib real pkg queries=() owners needed=()
  for bin in "$@"; do
    out=$(ldd "$bin") || fail "ldd $bin failed"
    grep -q "not found" <<<"$out" && fail "$bin: unresolved libraries: $(grep 'not found' <<<"$out")"
    mapfile -t -O "${#libs[@]}" libs < <(awk '$2 == "=>" && $3 ~ /^\// {print $3}' <<<"$out")
  done
  mapfile -t libs < <(printf '%s\n' "${libs[@]}" | grep -vE '/(libasan|libubsan|liblsan|libtsan)[.]|/ld-linux' | sort -u)
  # One dpkg -S for all (it is slow per call). With Debian 12's merged /usr a library may be
  # known to dpkg under /lib or /usr/lib, so ask for both and the real path.
  for lib in "${libs[@]}"; do queries+=("$lib" "$(readlink -f "$lib")" "/usr${lib#/usr}"); done
  owners=$(dpkg -S "${queries[@]}" 2>/dev/null || true)
  for lib in "${libs[@]}"; do
    real=$(readlink -f "$lib")
    pkg=$(awk -v a="$lib" -v b="$real" -v c="/usr${lib#/usr}" -F': ' '$2 == a || $2 == b || $2 == c {print $1; exit}' <<<"$owners")
    [[ -n $pkg ]] || fail "no Debian package owns $lib"
    needed+=("${pkg%%:*}")
  done
  ((${#needed[@]} > 5)) || fail "ldd found only ${#needed[@]} libraries in $*; is this a dynamic build?"
  printf '%s\n' "${needed[@]}" | sort -u | grep -vx libc6
}

# stage_packages NAME: the packages of the apt-get install in the stage `FROM ... AS NAME`.
stage_packages() {
  local listed
  # The stage's lines joined, then the words from `apt-get install` to the next `&&`.
  listed=$(awk -v name="$1" 'toupper($1) == "FROM" {rt = (tolower($3) == "as" && $4 == name); next} rt' "$dockerfile" |
    sed -e ':a' -e '/\\$/N; s/\\\n/ /; ta' | grep -o 'apt-get install[^&]*' | tr -s ' \t' '\n' |
    grep -E '^[a-z0-9][a-z0-9.+-]+$' | grep -vxE 'apt-get|install' | sort -u)
  [[ -n $listed ]] || fail "no apt-get install in the stage $1 of $dockerfile"
  echo "$listed"
}

# compare STAGE WANT HAVE ALLOWED...: the stage installs (HAVE) the packages WANT, plus at most ALLOWED.
compare() {
  local stage=$1 want=$2 have=$3 missing extra allowed=() a
  shift 3
  for a in "$@"; do allowed+=(-e "$a"); done
  missing=$(comm -23 <(echo "$want") <(echo "$have"))
  extra=$(comm -13 <(echo "$want") <(echo "$have") | grep -vx "${allowed[@]}" || true)
  [[ -z $missing ]] || fail "the stage $stage of $dockerfile lacks packages the binaries load: ${missing//$'\n'/ }"
  [[ -z $extra ]] || fail "the stage $stage of $dockerfile installs packages the binaries do not load: ${extra//$'\n'/ }"
  say "$stage installs the $(wc -l <<<"$want") library packages its binaries load (+ $*)"
}

server_bins=() tools_bins=()
while (($# > 0)) && [[ $1 != -- ]]; do server_bins+=("$1") && shift; done
(($# > 1)) || fail "usage: dockerfile_libs.sh DOCKERFILE SERVER_BINARY... -- MOTIONCTL TOOLS_BINARY..."
shift
tools_bins=("$@")

tools_stage=$(stage_packages motion-tools)
client_needed=$(comm -23 <(packages_of "${tools_bins[0]}") <(echo "$tools_stage"))
server_needed=$(sort -u <(packages_of "${server_bins[@]}") <(echo "$client_needed"))
compare motiond-runtime "$server_needed" "$(stage_packages motiond-runtime)" ca-certificates
tools_needed=$(comm -23 <(packages_of "${tools_bins[@]}") <(echo "$server_needed"))
compare motion-tools "$tools_needed" "$tools_stage" fonts-dejavu-core
say "passed"
