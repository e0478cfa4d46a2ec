#!/usr/bin/env bash
# ctest DeployDockerfileLibs: the runtime stage of the Dockerfile installs
# exactly the Debian packages whose shared libraries motiond and motionctl
# load (ldd of the built binaries, mapped to packages with dpkg -S), so the
# image neither misses a library nor carries extra ones. libc6 comes with
# debian:bookworm-slim; sanitizer runtimes (ASan builds) are not shipped.
#   tests/deploy/dockerfile_libs.sh DOCKERFILE BINARY...
set -euo pipefail
DEPLOY_TEST=DeployDockerfileLibs
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
dockerfile=${1:?usage: dockerfile_libs.sh DOCKERFILE BINARY...}
shift
need ldd "Debian package libc-bin"
need dpkg "Debian's package manager"

# Packages of every library the binaries load (the full closure, as ldd lists it).
libs=()
for bin in "$@"; do
  out=$(ldd "$bin") || fail "ldd $bin failed"
  grep -q "not found" <<<"$out" && fail "$bin: unresolved libraries: $(grep 'not found' <<<"$out")"
  mapfile -t -O "${#libs[@]}" libs < <(awk '$2 == "=>" && $3 ~ /^\// {print $3}' <<<"$out")
done
mapfile -t libs < <(printf '%s\n' "${libs[@]}" | grep -vE '/(libasan|libubsan|liblsan|libtsan)[.]|/ld-linux' | sort -u)
# One dpkg -S for all (it is slow per call). With Debian 12's merged /usr a
# library may be known to dpkg under /lib or /usr/lib, so ask for both and the real path.
queries=()
for lib in "${libs[@]}"; do queries+=("$lib" "$(readlink -f "$lib")" "/usr${lib#/usr}"); done
owners=$(dpkg -S "${queries[@]}" 2>/dev/null || true)
needed=()
for lib in "${libs[@]}"; do
  real=$(readlink -f "$lib")
  pkg=$(awk -v a="$lib" -v b="$real" -v c="/usr${lib#/usr}" -F': ' '$2 == a || $2 == b || $2 == c {print $1; exit}' <<<"$owners")
  [[ -n $pkg ]] || fail "no Debian package owns $lib"
  needed+=("${pkg%%:*}")
done
((${#needed[@]} > 5)) || fail "ldd found only ${#needed[@]} libraries; is this a dynamic build?"
mapfile -t needed < <(printf '%s\n' "${needed[@]}" | sort -u | grep -vx libc6)

# The packages of the runtime stage's apt-get install (from FROM ...-slim to the next FROM).
mapfile -t listed < <(awk '/^FROM .*bookworm-slim/ {rt=1; next} /^FROM / {rt=0} rt' "$dockerfile" |
  sed -n '/apt-get install/,/&&\|[^\\]$/p' | tr -s ' \\\t' '\n' |
  grep -E '^[a-z0-9][a-z0-9.+-]+$' | grep -vxE 'apt-get|install|rm' | sort -u)
((${#listed[@]} > 0)) || fail "no apt-get install found in the runtime stage of $dockerfile"

missing=$(comm -23 <(printf '%s\n' "${needed[@]}") <(printf '%s\n' "${listed[@]}"))
extra=$(comm -13 <(printf '%s\n' "${needed[@]}") <(printf '%s\n' "${listed[@]}") | grep -vx -e ca-certificates -e fonts-dejavu-core || true)
[[ -z $missing ]] || fail "the runtime stage of $dockerfile lacks packages the binaries load: ${missing//$'\n'/ }"
[[ -z $extra ]] || fail "the runtime stage of $dockerfile installs packages the binaries do not load: ${extra//$'\n'/ }"
say "runtime stage installs the ${#needed[@]} library packages the binaries load (+ ca-certificates, fonts-dejavu-core)"
say "passed"
