#!/usr/bin/env bash
# scripts/release-eval.sh refuses before any evaluation: a version that is not
# there (exit 2) and a version already in the log (exit 3, once per version).
#   release_eval_refusals.sh BUILD_DIR
set -euo pipefail
build=$1
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/gen/3"
: > "$tmp/gen/3/model.ckpt"
echo '{"model": "'"$tmp/gen"'", "version": 3}' > "$tmp/log.jsonl"
set +e
MOTION_RELEASE_LOG="$tmp/log.jsonl" "$repo/scripts/release-eval.sh" --build "$build" --model "$tmp/gen" --version 4 \
  2> "$tmp/missing.err"
missing=$?
MOTION_RELEASE_LOG="$tmp/log.jsonl" "$repo/scripts/release-eval.sh" --build "$build" --model "$tmp/gen" \
  2> "$tmp/again.err"
again=$?
set -e
[[ $missing == 2 ]] || { echo "missing version: exit $missing, expected 2"; cat "$tmp/missing.err"; exit 1; }
grep -q "no $tmp/gen/4/model.ckpt" "$tmp/missing.err"
[[ $again == 3 ]] || { echo "logged version: exit $again, expected 3"; cat "$tmp/again.err"; exit 1; }
grep -q "version 3 is already in $tmp/log.jsonl" "$tmp/again.err"
[[ $(wc -l < "$tmp/log.jsonl") == 1 ]]
echo "release-eval refusals: ok"
