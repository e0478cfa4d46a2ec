#!/usr/bin/env bash
# Final figures of the shipped classifiers on corpora they never saw: the
# untouched test corpus (`--corpus test`, 13 participants of their own) and
# two other seeds. Nothing is chosen from these numbers: the models, their
# epochs and every setting were fixed on the default corpus before this runs.
# One JSON object per line in docs/results/classifier-test.jsonl.
#   scripts/test-classifiers.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=docs/results/classifier-test.jsonl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$out"
for corpus in "--corpus test" "--seed 31415" "--seed 2718"; do
  dir="$work/${corpus##* }"
  # shellcheck disable=SC2086
  "$lab" synth --out "$dir" $corpus --threads "$threads"
  for task in weight balance strategy; do
    echo "== $task on $corpus" >&2
    "$lab" eval classifier --model "models/classifier-$task" --data "$dir" --task "$task" --json |
      sed "s|^{|{\"corpus\":\"${corpus}\",|" >>"$out"
  done
done
echo "wrote $out" >&2
