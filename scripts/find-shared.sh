# Sourced by scripts/test.sh and .ci/run: exports MOTION_SHARED_DIR, the
# read-only reference folder (goldens, spec, sample data): $MOTION_SHARED_DIR
# if set, else ../shared beside the checkout, else the workspace's /work/shared.
if [[ -z "${MOTION_SHARED_DIR:-}" ]]; then
  for candidate in "$PWD/../shared" /work/shared; do
    if [[ -d "$candidate/golden" ]]; then
      MOTION_SHARED_DIR=$(cd "$candidate" && pwd)
      break
    fi
  done
fi
if [[ -z "${MOTION_SHARED_DIR:-}" || ! -d "$MOTION_SHARED_DIR/golden" ]]; then
  echo "cannot find the shared reference folder (../shared); set MOTION_SHARED_DIR" >&2
  exit 1
fi
export MOTION_SHARED_DIR
