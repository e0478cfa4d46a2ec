#!/usr/bin/env bash
# A hostile client against a live motiond on loopback (docs/reliability.md,
# sections 11-15). motiond serves a copy of the bundled models with its
# metrics port, the HTTP/JSON API, --insecure-admin, and 2 s stream idle and
# HTTP request timeouts; motion-adversary tries each case and prints what it
# tried and saw: random HTTP requests to both HTTP ports, malformed JSON, a
# wrong content type, a 100 MB body, 1,000 idle and slow-loris connections,
# repeated tasks, version changes that cannot serve, integer and string
# fields at their limits, one ClassifyStream chunk at the frame limit while
# the health check is timed, a client that never reads, cancelled Train jobs.
# Fails when any case fails or motiond dies. About 2 minutes.
#   scripts/adversarial.sh [--build DIR] [--http-requests N] [--train-jobs N] [--idle-connections N]
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$repo_root/build/ci
adversary_flags=()
while (($#)); do
  case $1 in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --http-requests | --train-jobs | --idle-connections) adversary_flags+=("$1" "$2"); shift 2 ;;
    -h | --help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
DEPLOY_TEST=adversarial
source "$repo_root/tests/deploy/lib.sh"
watchdog 400  # stops the script and its server before ctest's timeout
motiond=$build/server/motiond motionctl=$build/client/motionctl
adversary=$build/tests/adversarial/motion-adversary
[[ -x $adversary ]] || fail "no $adversary (build the tests first)"
cp -a "$repo_root/models" "$WORK/models"
ulimit -n 4096  # 1,000 idle HTTP connections on each side
start_motiond "$motiond" "$motionctl" "$WORK/models" --http --insecure-admin --stream-idle-timeout 2 \
  --http-request-timeout 2
http_port=$HTTP_PORT
rc=0
"$adversary" --target "$GRPC_ADDR" --metrics-port "${METRICS_ADDR##*:}" --http-port "$http_port" \
  --server-pid "$MOTIOND_PID" --idle-timeout 2 --http-request-timeout 2 "${adversary_flags[@]}" || rc=$?
kill -0 "$MOTIOND_PID" 2>/dev/null || { tail_log "$MOTIOND_LOG"; fail "motiond died"; }
((rc == 0)) || { tail_log "$MOTIOND_LOG"; fail "$rc case(s) failed"; }
say "every case answered as it should; motiond alive"
