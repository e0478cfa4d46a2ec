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

# The version motiond serves under the default policy (the newest not listed
# as unserved in versions.json, where the promotion gate puts a refused one),
# then the newest version when the gate refused it.
versions_to_test() {
  local dir=$1 unserved="" newest served v
  [[ -f $dir/versions.json ]] &&
    unserved=$(tr -d '\n ' <"$dir/versions.json" | sed -n 's/.*"unserved":\[\([0-9,]*\)\].*/\1/p' | tr ',' ' ')
  newest=$(find "$dir" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -n 1)
  for v in $(find "$dir" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -rn); do
    [[ " $unserved " == *" $v "* ]] || { served=$v; break; }
  done
  echo "$served"
  [[ $newest != "$served" ]] && echo "$newest"
  return 0
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: >"$out"
for corpus in "--corpus test" "--seed 31415" "--seed 2718"; do
  dir="$work/${corpus##* }"
  # shellcheck disable=SC2086
  "$lab" synth --out "$dir" $corpus --threads "$threads"
  for task in weight balance strategy; do
    for version in $(versions_to_test "models/classifier-$task"); do
      echo "== $task version $version on $corpus" >&2
      "$lab" eval classifier --model "models/classifier-$task/$version/model.ckpt" --data "$dir" --task "$task" \
        --json | sed "s|^{|{\"corpus\":\"${corpus}\",\"version\":${version},|" >>"$out"
    done
  done
done
echo "wrote $out" >&2
