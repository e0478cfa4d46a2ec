# shellcheck shell=bash
# Helpers of scripts/image-check.sh and scripts/replicas-check.sh (sourced): podman as these
# machines run it (runc, cgroupfs, a containers.conf without default ulimits), the local
# Debian base images, the image build, and waiting for a container to serve.
set -euo pipefail

REPO_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
IMAGE_CACHE=${MOTION_IMAGE_CACHE:-/var/cache/motion-image-check}
SERVER_IMAGE=localhost/motion/motiond:0.1.0
TOOLS_IMAGE=localhost/motion/motion-tools:0.1.0
BALANCER_IMAGE=localhost/motion/balancer:0.1.0
BASE_FULL=docker.io/library/debian:bookworm
BASE_SLIM=docker.io/library/debian:bookworm-slim
CHECK_NAME=${CHECK_NAME:-$(basename "$0" .sh)}
# shellcheck source=scripts/ports-lib.sh
source "$REPO_ROOT/scripts/ports-lib.sh"

say() { echo "[$CHECK_NAME +${SECONDS}s] $*"; }
fail() {
  echo "[$CHECK_NAME] FAIL: $*" >&2
  exit 1
}
need() { command -v "$1" >/dev/null 2>&1 || fail "'$1' is not installed; scripts/install-deps.sh --image-check"; }

# need_root_and TOOL...: the scripts run as root (podman build --isolation=chroot and
# debootstrap need it) with TOOL... installed.
need_root_and() {
  (($(id -u) == 0)) || fail "run as root (podman build --isolation=chroot and debootstrap need it)"
  local tool
  for tool in "$@"; do need "$tool"; done
}

# remove_at_exit WHAT COMMAND...: on exit, COMMAND (it removes WHAT) and the folder WORK; after a
# failure with KEEP set, both are kept and named.
remove_at_exit() {
  KEPT=$1
  shift
  AT_EXIT=("$@")
  trap finish EXIT
}
finish() {
  local rc=$?
  trap - EXIT
  if ((rc != 0)) && [[ -n ${KEEP:-} ]]; then
    echo "[$CHECK_NAME] kept $WORK and $KEPT" >&2
    exit "$rc"
  fi
  "${AT_EXIT[@]}" >/dev/null 2>&1 || true
  rm -rf "$WORK"
  exit "$rc"
}

# podman with the runtime and cgroup manager these machines need; CONTAINERS_CONF is the file
# write_containers_conf wrote (no default ulimits: the runtime may not raise them here).
pm() { podman --runtime runc --cgroup-manager=cgroupfs "$@"; }

write_containers_conf() {
  local file=$1
  cat >"$file" <<'EOF'
[containers]
default_ulimits = []

[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
EOF
  export CONTAINERS_CONF=$file
}

# apt_as_in_debian_images TREE: the apt configuration of Debian's own container images: no
# package caches (pkgcache.bin, srcpkgcache.bin: 80 MB once bookworm-updates and -security are
# listed) and no downloaded .deb files kept after an install.
apt_as_in_debian_images() {
  cat >"$1/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
  echo 'Acquire::Languages "none";' >"$1/etc/apt/apt.conf.d/docker-no-languages"
}

# The Debian 12 tree of `debootstrap --variant=minbase bookworm` (debootstrap's default
# mirror) as a tarball in IMAGE_CACHE, made once. The apt sources are those of Debian's
# images: bookworm, bookworm-updates and bookworm-security.
minbase_tarball() {
  local tar=$IMAGE_CACHE/bookworm-minbase.tar tree=$IMAGE_CACHE/minbase.partial
  if [[ -f $tar ]]; then
    echo "$tar"
    return
  fi
  mkdir -p "$IMAGE_CACHE"
  rm -rf "$tree"
  say "debootstrap --variant=minbase bookworm (once; cached in $IMAGE_CACHE)" >&2
  debootstrap --variant=minbase bookworm "$tree" >"$IMAGE_CACHE/debootstrap.log" 2>&1 ||
    fail "debootstrap failed: $(tail -5 "$IMAGE_CACHE/debootstrap.log")"
  rm -f "$tree/etc/apt/sources.list"
  cat >"$tree/etc/apt/sources.list.d/debian.sources" <<'EOF'
Types: deb
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  apt_as_in_debian_images "$tree"
  rm -rf "$tree"/var/lib/apt/lists/* "$tree"/var/cache/apt/*.bin "$tree"/var/cache/apt/archives/*.deb
  tar -C "$tree" --numeric-owner -cf "$tar.partial" . && mv "$tar.partial" "$tar"
  rm -rf "$tree"
  echo "$tar"
}

# The slim variant, as Debian's bookworm-slim is made: no documentation, manual pages or
# locales, and a dpkg configuration that keeps packages installed later from adding them.
slim_tarball() {
  local full=$1 tar=$IMAGE_CACHE/bookworm-slim.tar tree=$IMAGE_CACHE/slim.partial
  if [[ -f $tar && $tar -nt $full ]]; then
    echo "$tar"
    return
  fi
  rm -rf "$tree" && mkdir -p "$tree"
  tar -C "$tree" -xf "$full"
  cat >"$tree/etc/dpkg/dpkg.cfg.d/docker-slim" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
EOF
  find "$tree/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
  find "$tree/usr/share/doc" -mindepth 1 -type d -empty -delete
  rm -rf "$tree"/usr/share/man/* "$tree"/usr/share/groff/* "$tree"/usr/share/info/* \
    "$tree"/usr/share/lintian/* "$tree"/usr/share/linda/* "$tree"/usr/share/locale/*
  tar -C "$tree" --numeric-owner -cf "$tar.partial" . && mv "$tar.partial" "$tar"
  rm -rf "$tree"
  echo "$tar"
}

# import_base TARBALL IMAGE: imports TARBALL as IMAGE unless IMAGE is that tarball already (the
# label motion.base.sha256).
import_base() {
  local sum
  sum=$(sha256sum "$1" | cut -d' ' -f1)
  [[ $(pm image inspect --format '{{index .Labels "motion.base.sha256"}}' "$2" 2>/dev/null) == "$sum" ]] && return
  pm import -q --change 'CMD ["bash"]' --change "LABEL motion.base.sha256=$sum" "$1" "$2" >/dev/null
}

# debian:bookworm and debian:bookworm-slim in local storage (no registry is reachable), imported
# from the cached trees (delete IMAGE_CACHE to make them again).
make_base_images() {
  local full slim
  full=$(minbase_tarball)
  slim=$(slim_tarball "$full")
  import_base "$full" "$BASE_FULL"
  import_base "$slim" "$BASE_SLIM"
  say "base images: $BASE_FULL $(image_mb "$BASE_FULL") MB, $BASE_SLIM $(image_mb "$BASE_SLIM") MB"
}

image_bytes() { pm image inspect --format '{{.Size}}' "$1"; }
image_mb() { echo $(($(image_bytes "$1") / 1000000)); }

# build_context DIR: the committed HEAD of the checkout, as a clean clone has it, in DIR (so the
# two builds of one run see the same sources, and the image is that of a commit), and the
# playground's three.js.
build_context() {
  mkdir -p "$1"
  git -C "$REPO_ROOT" archive --format=tar HEAD | tar -x -C "$1"
  # three.js, which motiond serves with the playground: the npm package install-deps installed
  # (pinned by clients/playground/package-lock.json), not in git.
  local three="$REPO_ROOT/clients/playground/node_modules/three"
  [[ -f $three/build/three.module.min.js ]] || fail "$three is missing: run scripts/install-deps.sh (npm ci there)"
  mkdir -p "$1/clients/playground/node_modules"
  cp -a "$three" "$1/clients/playground/node_modules/"
  if [[ -n $(git -C "$REPO_ROOT" status --porcelain --untracked-files=no) ]]; then
    say "note: uncommitted changes are not in the images (they are built from HEAD)"
  fi
}

# build_image CONTEXT TARGET TAG LOG: podman build of one stage of CONTEXT's Dockerfile (docker
# format: OCI images drop HEALTHCHECK), showing the steps and ninja's progress as it goes.
build_image() {
  local context=$1 target=$2 tag=$3 log=$4
  say "building $tag (--target $target; log $log)"
  nice -n 10 podman --runtime runc --cgroup-manager=cgroupfs build --isolation=chroot --pull=never \
    --format docker --layers --label "motion.commit=$(git -C "$REPO_ROOT" rev-parse HEAD)" \
    --target "$target" -t "$tag" -f "$context/Dockerfile" "$context" 2>&1 |
    tee -a "$log" | grep --line-buffered -E '^\[[0-9]+/[0-9]+\] (STEP|Linking)|^COMMIT|^Error|error:' |
    sed -u "s/^/[$CHECK_NAME]   /" || true
  pm image exists "$tag" || fail "podman build --target $target failed: $(tail -20 "$log")"
}

# serving_after T0 CTL ADDR SECONDS: polls the standard health check until SERVING and prints
# the seconds from T0 (date +%s.%N) to the first SERVING answer; fails after SECONDS.
serving_after() {
  local t0=$1 ctl=$2 addr=$3 limit=$4
  while ! "$ctl" --addr "$addr" --deadline 1 health >/dev/null 2>&1; do
    (($(date +%s) - ${t0%.*} < limit)) || return 1
    sleep 0.02
  done
  awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f\n", b - a }'
}

# motionctl and motion-lab of the tools image, run on the host (its Debian libraries are the
# image's: scripts/install-deps.sh).
host_clients() {
  mkdir -p "$WORK/bin"
  pm rm -f motion-check-copy >/dev/null 2>&1 || true
  pm create --pull=never --name motion-check-copy "$TOOLS_IMAGE" >/dev/null
  pm cp motion-check-copy:/usr/local/bin/motionctl "$WORK/bin/motionctl"
  pm cp motion-check-copy:/usr/local/bin/motion-lab "$WORK/bin/motion-lab"
  pm rm motion-check-copy >/dev/null
  CTL=$WORK/bin/motionctl LAB=$WORK/bin/motion-lab
  "$CTL" --help >/dev/null 2>&1 || fail "the tools image's motionctl does not run on this host: $("$CTL" --help 2>&1 | head -3)"
}

# A writable copy of the bundled models in WORK/models (the mounted repository) and an admin
# token in WORK/token, readable by the containers' user.
prepare_volume() {
  cp -r "$REPO_ROOT/models" "$WORK/models"
  rm -f "$WORK"/models/*/training.ckpt
  chmod -R a+rX "$WORK/models"
  head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$WORK/token"
  chmod 0644 "$WORK/token"
}

# served_versions MOTIONCTL...: "<model> <version>" for each model that `MOTIONCTL... models` lists
# (MOTIONCTL...: the motionctl command with its --addr).
served_versions() {
  "$@" models --json | python3 -c '
import json, sys
for line in sys.stdin:
    if line.strip():
        m = json.loads(line)
        print(m["name"], m.get("version", 0))'
}

# build_server_and_tools: both images from HEAD (in WORK/context), logging to WORK/build.log.
build_server_and_tools() {
  build_context "$WORK/context"
  build_image "$WORK/context" motiond "$SERVER_IMAGE" "$WORK/build.log"
  build_image "$WORK/context" motion-tools "$TOOLS_IMAGE" "$WORK/build.log"
}

# image_commit IMAGE: the commit an image was built from (its label motion.commit), short.
image_commit() {
  local c
  c=$(pm image inspect --format '{{index .Labels "motion.commit"}}' "$1" 2>/dev/null)
  echo "${c:0:7}"
}

