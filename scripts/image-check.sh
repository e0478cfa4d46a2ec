#!/usr/bin/env bash
# The service images, built and run as an operator runs them: makes the local debian:bookworm and
# debian:bookworm-slim base images (debootstrap, cached), builds the server image (motiond) and
# the tools image (motion-tools) from the repository's Dockerfile with podman, and runs the server
# with a read-only root filesystem as user 10001, the model repository mounted as a volume and its
# gRPC, HTTP and metrics ports on the loopback. From the host, with the tools image's motionctl
# and motion-lab: the standard health check, ListModels, Classify of a simulated trial, Generate,
# the HTTP/JSON health, a metrics scrape checked by promtool, the image's own HEALTHCHECK, a hot
# reload of a version copied into the mounted repository, and `podman stop` draining a call in
# flight; also the tools image's generate --render and the container's peak memory. Prints the
# image's size above its base (per layer and per Debian package) and the time from start to
# SERVING, and fails above 150 MB or 2 s; then runs scripts/replicas-check.sh. Root, podman, runc,
# debootstrap and haproxy (scripts/install-deps.sh --image-check), and promtool and curl (the
# main group).
#   scripts/image-check.sh                  everything (about 10 min on 2 cores from a cold cache,
#                                           about 1 min when the build is cached)
#   scripts/image-check.sh --no-build       the images as they are in local storage
#   scripts/image-check.sh --no-replicas    without scripts/replicas-check.sh
#   KEEP=1 scripts/image-check.sh           keep the work folder and the containers on failure
set -euo pipefail
# shellcheck source=scripts/image-lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/image-lib.sh"

SERVER=motion-check-server
MODEL_ROOT=/var/lib/motion/models
GRACE_S=20
STOP_TIMEOUT_S=30
# The server image's own layers may weigh this much (MB) above debian:bookworm-slim.
MAX_ABOVE_MB=150
# ... and be SERVING within this many seconds of podman start.
MAX_START_S=2

parse_args() {
  BUILD=1 REPLICAS=1
  for a in "$@"; do
    case $a in
      --no-build) BUILD=0 ;;
      --no-replicas) REPLICAS=0 ;;
      *) fail "unknown option '$a' (--no-build, --no-replicas)" ;;
    esac
  done
}

build_images() {
  local t0=$SECONDS
  build_server_and_tools
  BUILD_S=$((SECONDS - t0))
  say "built both images in ${BUILD_S} s"
}

# report_layers IMAGE BASE: the image's own layers (all but the bottom one, the base's import)
# over 0.1 MB, from podman history; sets ABOVE_MB, the MB above BASE.
report_layers() {
  local image=$1 base=$2
  ABOVE_MB=$((($(image_bytes "$image") - $(image_bytes "$base")) / 1000000))
  say "$image: $(image_mb "$image") MB, $ABOVE_MB MB above $base; its own layers:"
  pm history --format json "$image" | python3 -c '
import json, sys
layers = json.load(sys.stdin)[:-1]
for layer in layers:
    if layer["size"] >= 100000:
        print("    %7.1f MB  %s" % (layer["size"] / 1e6, layer["CreatedBy"].replace("/bin/sh -c ", "")[:100]))'
}

# run_once ARGS...: a throwaway container as root, from local storage only, without its HEALTHCHECK.
run_once() { pm run --rm --pull=never --no-healthcheck --user 0 "$@" 2>>"$WORK/podman.log"; }

# What each Debian package added to the base weighs (its files as installed, in MB): the packages
# of IMAGE that BASE lacks, largest first.
report_packages() {
  local image=$1 base=$2
  say "$image: Debian packages beyond $base (MB of their files as installed)"
  comm -13 <(run_once --entrypoint dpkg-query "$base" -W -f '${Package}\n' | sort) \
    <(run_once --entrypoint dpkg-query "$image" -W -f '${Package}\n' | sort) >"$WORK/added"
  run_once -i --entrypoint /bin/sh "$image" -c '
    while read -r p; do
      bytes=$(dpkg -L "$p" | while read -r f; do [ -f "$f" ] && [ ! -L "$f" ] && stat -c %s "$f"; done |
        awk "{ s += \$1 } END { print s + 0 }")
      echo "$bytes $p"
    done' <"$WORK/added" | sort -rn | awk '{ t += $1; printf "    %6.1f MB  %s\n", $1 / 1e6, $2 } END { printf "    %6.1f MB  in all\n", t / 1e6 }'
}

run_server() {
  read -r GRPC_PORT HTTP_PORT METRICS_PORT < <(free_ports 3)
  ADDR=127.0.0.1:$GRPC_PORT
  pm create --pull=never --name "$SERVER" --read-only --user 10001:10001 --stop-timeout "$STOP_TIMEOUT_S" \
    -v "$WORK/models:$MODEL_ROOT:ro" -v "$WORK/token:/etc/motion/token:ro" \
    -e MOTIOND_MODEL_ROOT="$MODEL_ROOT" -e MOTIOND_AUTH_TOKEN_FILE=/etc/motion/token \
    -p "127.0.0.1:$GRPC_PORT:50051" -p "127.0.0.1:$HTTP_PORT:8080" -p "127.0.0.1:$METRICS_PORT:9090" \
    "$SERVER_IMAGE" --max-in-flight=64 --grace="$GRACE_S" >/dev/null
  local t0
  t0=$(date +%s.%N)
  # (podman logs that it cannot reach systemd to time the HEALTHCHECK: podman healthcheck run below runs it.)
  pm start "$SERVER" >/dev/null 2>>"$WORK/podman.log"
  START_S=$(serving_after "$t0" "$CTL" "$ADDR" 30) || fail "not SERVING 30 s after start: $(pm logs --tail 20 "$SERVER" 2>&1)"
  say "start to SERVING: $START_S s (podman start included)"
  awk -v s="$START_S" -v max="$MAX_START_S" 'BEGIN { exit !(s < max) }' ||
    fail "SERVING $START_S s after start (at most $MAX_START_S s)"
}

check_container() {
  [[ $(pm exec "$SERVER" id -u) == 10001 ]] || fail "motiond does not run as uid 10001"
  ! pm exec "$SERVER" touch /usr/local/bin/x 2>/dev/null || fail "the root filesystem is writable"
  if pm exec "$SERVER" sh -c 'ldd /usr/local/bin/motiond /usr/local/bin/motionctl' | grep "not found"; then
    fail "the server image lacks libraries its binaries load"
  fi
  # The preStop command of deploy/k8s/deployment.yaml runs in the image as it is run there.
  local pre_stop=()
  mapfile -t pre_stop < <(python3 -c '
import sys, yaml
for doc in yaml.safe_load_all(open(sys.argv[1])):
    for c in doc["spec"]["template"]["spec"]["containers"]:
        print("\n".join(c["lifecycle"]["preStop"]["exec"]["command"]))' "$REPO_ROOT/deploy/k8s/deployment.yaml")
  ((${#pre_stop[@]} > 0)) || fail "deploy/k8s/deployment.yaml has no preStop command"
  pm exec "$SERVER" "${pre_stop[@]}" || fail "the Deployment's preStop command '${pre_stop[*]}' fails in the image"
  say "runs as uid 10001 on a read-only root; every library of motiond and motionctl resolves;" \
    "the Deployment's preStop '${pre_stop[*]}' runs"
}

check_calls() {
  local out
  out=$("$CTL" --addr "$ADDR" health) || fail "health: $out"
  [[ $out == *SERVING* ]] || fail "health: $out"
  local served
  served=$(served_versions "$CTL" --addr "$ADDR") || fail "ListModels failed"
  local folder model
  for folder in "$WORK"/models/*/; do  # every model folder of the mounted repository
    model=$(basename "$folder")
    compgen -G "$folder[0-9]*" >/dev/null || continue
    grep -q "^$model " <<<"$served" || fail "ListModels does not list $model: $served"
  done
  "$LAB" synth --out "$WORK/corpus" --participants 1 --seed 5 >/dev/null 2>&1 || fail "motion-lab synth"
  local trials=("$WORK"/corpus/P*.csv)
  "$CTL" --addr "$ADDR" classify "${trials[0]}" >"$WORK/classify.txt" || fail "Classify failed"
  { grep -q weight "$WORK/classify.txt" && grep -q balance "$WORK/classify.txt"; } ||
    fail "Classify: $(cat "$WORK/classify.txt")"
  "$CTL" --addr "$ADDR" generate --weight heavy --balance balanced --seed 7 --count 2 --out "$WORK/gen" \
    >"$WORK/generate.txt" || fail "Generate failed"
  [[ -s $WORK/gen/motion_0001.csv ]] || fail "Generate wrote no motions: $(cat "$WORK/generate.txt")"
  [[ $(curl -sf "http://127.0.0.1:$HTTP_PORT/v1/health") == *'"SERVING"'* ]] || fail "HTTP /v1/health is not SERVING"
  curl -sf "http://127.0.0.1:$HTTP_PORT/" | grep -q "motion playground" || fail "the image serves no playground at /"
  say "health SERVING, ListModels ($(tr '\n' ' ' <<<"$served")), Classify of a simulated trial, Generate, HTTP /v1/health, the playground at /: passed"
}

# The tools image as docs/operations.md runs it: generate --render into a mounted folder.
check_tools_image() {
  mkdir -p "$WORK/render"
  run_once --network host --user "$(id -u):$(id -g)" -v "$WORK/render:/out" "$TOOLS_IMAGE" --addr "$ADDR" \
    generate --weight heavy --balance balanced --seed 3 --out /out --render png >/dev/null ||
    fail "the tools image's generate --render failed: $(tail -3 "$WORK/podman.log")"
  [[ $(head -c 8 "$WORK/render/motion_0000.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
    fail "the tools image's generate --render wrote no PNG"
  ! pm exec "$SERVER" motionctl --addr 127.0.0.1:50051 generate --weight heavy --balance balanced \
    --out /tmp/render --render png >/dev/null 2>&1 || fail "the server image's motionctl draws; it should refuse"
  say "tools image: generate --render png drew a PNG; the server image's motionctl refuses --render"
}

check_metrics() {
  curl -sf "http://127.0.0.1:$METRICS_PORT/metrics" >"$WORK/metrics.txt" || fail "no /metrics on the metrics port"
  promtool check metrics <"$WORK/metrics.txt" || fail "promtool check metrics found problems"
  grep -q '^motion_generated_sequences_total' "$WORK/metrics.txt" || fail "/metrics lacks motion_generated_sequences_total"
  say "metrics scrape: $(grep -c '^motion_' "$WORK/metrics.txt") motion_ samples; promtool check metrics: passed"
}

check_healthcheck() {
  local hc
  hc=$(pm image inspect --format '{{json .Config.Healthcheck}}' "$SERVER_IMAGE")
  [[ $hc == *motionctl*health* ]] || fail "the image has no motionctl health HEALTHCHECK: $hc"
  pm healthcheck run "$SERVER" >/dev/null || fail "podman healthcheck run: unhealthy"
  say "the image's HEALTHCHECK (podman healthcheck run): healthy"
}

# generated_version ADDR: the generator version Generate answers from.
generated_version() {
  "$CTL" --addr "$1" generate --weight heavy --balance balanced --seed 1 --count 1 --out "$WORK/gen-v" |
    sed -n 's/.* from generator-cond version \([0-9]*\),.*/\1/p'
}

# Publishes a new generator version into the mounted repository (copied under another name,
# then renamed into place) and reloads through ReloadModels with the token.
check_hot_reload() {
  local before after dir=$WORK/models/generator-cond
  before=$(generated_version "$ADDR")
  [[ -n $before ]] || fail "cannot tell which generator version Generate serves"
  local next=$((before + 1))
  cp -r "$dir/$before" "$dir/.incoming-$next"
  chmod -R a+rX "$dir/.incoming-$next"
  mv "$dir/.incoming-$next" "$dir/$next"
  "$CTL" --addr "$ADDR" --token-file "$WORK/token" reload >/dev/null || fail "reload refused"
  after=$(generated_version "$ADDR")
  [[ $after == "$next" ]] || fail "after the reload Generate serves version '$after', not $next"
  say "hot reload: generator-cond $before -> $after from the mounted repository"
}

# The container's peak memory (its cgroup's high-water mark, v1 or v2) after the checks and a
# 1024-motion Generate, the largest request motiond takes.
report_peak_memory() {
  "$CTL" --addr "$ADDR" --deadline 60 generate --weight heavy --balance balanced --count 1024 \
    --out "$WORK/gen-peak" >/dev/null || fail "a 1024-motion Generate failed"
  local bytes
  bytes=$(pm exec "$SERVER" sh -c 'cat /sys/fs/cgroup/memory/memory.max_usage_in_bytes 2>/dev/null ||
    cat /sys/fs/cgroup/memory.peak') || fail "cannot read the container's peak memory"
  PEAK_MB=$((bytes / 1000000))
  say "peak memory of the container after the checks and a 1024-motion Generate: $PEAK_MB MB"
}

# A large Generate in flight when `podman stop` sends SIGTERM completes; motiond exits 0 within
# its grace period.
check_drain() {
  "$CTL" --addr "$ADDR" --deadline 60 generate --weight heavy --balance balanced --count 1024 \
    --out "$WORK/gen-drain" >"$WORK/drain.txt" 2>&1 &
  local call=$! t0 stop_s code
  sleep 0.3
  kill -0 "$call" 2>/dev/null || fail "the drain call ended before the stop; make it larger"
  t0=$SECONDS
  pm stop -t "$STOP_TIMEOUT_S" "$SERVER" >/dev/null 2>>"$WORK/podman.log"
  stop_s=$((SECONDS - t0))
  wait "$call" || fail "the call in flight at podman stop failed: $(tail -3 "$WORK/drain.txt")"
  code=$(pm inspect --format '{{.State.ExitCode}}' "$SERVER")
  [[ $code == 0 ]] || fail "motiond exited $code on SIGTERM"
  ((stop_s < GRACE_S)) || fail "podman stop took $stop_s s (grace $GRACE_S s)"
  # (To a file first: grep -q would stop reading early, and podman logs fail on the broken pipe.)
  pm logs "$SERVER" >"$WORK/server.log" 2>&1
  grep -q 'SIGTERM' "$WORK/server.log" || fail "the log does not show the SIGTERM"
  say "podman stop: the 1024-motion Generate in flight completed, exit 0 after ${stop_s} s (grace ${GRACE_S} s)"
}

main() {
  parse_args "$@"
  need_root_and podman runc debootstrap promtool curl python3
  WORK=$(mktemp -d /tmp/motion-image-check.XXXXXX)
  remove_at_exit "container $SERVER" pm rm -f -t 0 "$SERVER"
  write_containers_conf "$WORK/containers.conf"
  pm rm -f -t 0 "$SERVER" >/dev/null 2>&1 || true
  make_base_images
  BUILD_S=0
  ((BUILD == 0)) || build_images
  { pm image exists "$SERVER_IMAGE" && pm image exists "$TOOLS_IMAGE"; } || fail "no $SERVER_IMAGE or $TOOLS_IMAGE to check"
  local above tools_above
  report_layers "$SERVER_IMAGE" "$BASE_SLIM"
  above=$ABOVE_MB
  report_packages "$SERVER_IMAGE" "$BASE_SLIM"
  report_layers "$TOOLS_IMAGE" "$BASE_SLIM"
  tools_above=$ABOVE_MB
  report_packages "$TOOLS_IMAGE" "$SERVER_IMAGE"
  ((above <= MAX_ABOVE_MB)) || fail "the server image is $above MB above its base (at most $MAX_ABOVE_MB)"
  host_clients
  prepare_volume
  run_server
  check_container
  check_calls
  check_tools_image
  check_metrics
  check_healthcheck
  check_hot_reload
  report_peak_memory
  check_drain
  if ((REPLICAS == 1)); then "$REPO_ROOT/scripts/replicas-check.sh" --no-build; fi
  say "passed: images of commit $(image_commit "$SERVER_IMAGE"), server image ${above} MB above $BASE_SLIM" \
    "(tools ${tools_above} MB), start to SERVING ${START_S} s, peak memory ${PEAK_MB} MB, build ${BUILD_S} s"
}

main "$@"
