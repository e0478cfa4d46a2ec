#!/usr/bin/env bash
# Final figures of the shipped classifiers on corpora they never saw: the
# untouched test corpus (`--corpus test`, 13 participants of their own) and
# two other seeds. Nothing is chosen from these numbers: the models, their
# epochs and every setting were fixed on the default corpus before this runs.
# Each model's serving version is evaluated, and its newest version too when
# the promotion gate left that one unserved.
# One JSON object per line in docs/results/classifier-test.jsonl.
#   scripts/test-classifiers.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=docs/results/classifier-test.jsonl

# The version a default motiond serves (`motion-lab check-models --json`,
# which applies versions.json as motiond does; read once), then the newest
# version when that is another (a candidate the promotion gate left unserved).
repository_check=$("$lab" check-models models --json || true)
versions_to_test() {
  python3 -c '
import json, sys
folder = next(m for m in json.loads(sys.argv[2])["models"] if m["model"] == sys.argv[1])
served, newest = folder["default_version"], folder["versions"][-1]["version"]
print(served)
if newest != served:
    print(newest)' "$1" "$repository_check"
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$out"
for corpus in "--corpus test" "--seed 31415" "--seed 2718"; do
  dir="$work/${corpus##* }"
  # shellcheck disable=SC2086
  "$lab" synth --out "$dir" $corpus --threads "$threads"
  for task in weight balance strategy; do
    for version in $(versions_to_test "classifier-$task"); do
      echo "== $task version $version on $corpus" >&2
      "$lab" eval classifier --model "models/classifier-$task/$version/model.ckpt" --data "$dir" --task "$task" \
        --json | sed "s|^{|{\"corpus\":\"${corpus}\",\"version\":${version},|" >>"$out"
    done
  done
done
echo "wrote $out" >&2
