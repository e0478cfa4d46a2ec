#!/usr/bin/env bash
# The classifier experiments of docs/results.md: every table there comes from
# one line of this script. Each run trains --seeds models from scratch on the
# default simulated corpus and reports the validation metrics' mean and
# spread (motion-lab eval classifier, experiment mode), one JSON object per
# line in OUT (default docs/results/classifier.jsonl).
#   scripts/eval-classifiers.sh [--epochs N] [--seeds N] [--threads N] [--build DIR] [--out FILE]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
epochs=100
seeds=3
threads=0
build=build/release
out=docs/results/classifier.jsonl
while (($#)); do
  case "$1" in
    --epochs) epochs=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
lab=("$build/tools/motion-lab" eval classifier --json --epochs "$epochs" --seeds "$seeds" --threads "$threads")
mkdir -p "$(dirname "$out")"
: >"$out"
run() {
  echo "== motion-lab eval classifier $*" >&2
  "${lab[@]}" "$@" >>"$out"
}
for task in weight balance strategy; do
  run --task "$task" --split study
done
for task in weight balance strategy; do
  run --task "$task" --split lpo --held-out 3
done
run --task weight --split study --augment none
run --task weight --split study --augment rotation --augment-factor 4
run --task weight --split study --arch lstm
echo "wrote $out" >&2
