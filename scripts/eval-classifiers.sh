#!/usr/bin/env bash
# The classifier experiments of docs/results-history.md: every table there comes from
# one line of this script. Each run trains --seeds models from scratch on a
# simulated corpus and reports the validation metrics' mean and spread
# (motion-lab eval classifier, experiment mode), one JSON object per line.
# "Validation" is the accuracy of the best validation epoch: these figures
# choose epochs, so they are not test figures (the untouched test corpus is
# scripts/test-classifiers.sh's).
#   scripts/eval-classifiers.sh [--epochs N] [--seeds N] [--threads N] [--build DIR]
#                               [--part calibration|generalisation|baselines|ablation|all] [--out FILE]
#                               [--corpus-seed S]
# Parts (each its own file under docs/results/ unless --out):
#   calibration     the study split on the default corpus
#   generalisation  leave-participants-out on the default corpus, the study split on two other seeds
#   baselines    the study's weight rows: no augmentation, rotation x4, the LSTM
#   ablation     per cue, its label's accuracy without it, and with only it (the label's other cues off);
#                with --corpus-seed S on the corpus of that simulator seed (classifier-ablation-seed-S.jsonl)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
epochs=100
seeds=3
threads=0
build=build/release
part=all
out=""
corpus_seed=""
while (($#)); do
  case "$1" in
    --epochs) epochs=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --part) part=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --corpus-seed) corpus_seed=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
lab=("$build/tools/motion-lab" eval classifier --json --epochs "$epochs" --threads "$threads")
other_seeds=(31415 2718)
cues=(weight-tempo weight-load weight-posture balance-tempo balance-lift balance-tilt balance-gaze
  balance-steadying strategy-posture)

target=""
begin() {
  target=${out:-docs/results/classifier-$1.jsonl}
  mkdir -p "$(dirname "$target")"
  : >"$target"
}
run() {
  echo "== motion-lab eval classifier $*" >&2
  "${lab[@]}" "$@" >>"$target"
}

calibration() {
  begin calibration
  for task in weight balance strategy; do run --seeds "$seeds" --task "$task" --split study; done
}

generalisation() {
  begin generalisation
  for task in weight balance strategy; do run --seeds "$seeds" --task "$task" --split lpo --held-out 3; done
  for s in "${other_seeds[@]}"; do
    for task in weight balance strategy; do run --seeds "$seeds" --corpus-seed "$s" --task "$task" --split study; done
  done
}

baselines() {
  begin baselines
  run --seeds "$seeds" --task weight --split study --augment none
  run --seeds "$seeds" --task weight --split study --augment rotation --augment-factor 4
  run --seeds "$seeds" --task weight --split study --arch lstm
}

# One seed per row: 17 rows.
ablation() {
  local cue label other off corpus=()
  if [[ -n $corpus_seed ]]; then
    begin "ablation-seed-$corpus_seed"
    corpus=(--corpus-seed "$corpus_seed")
  else
    begin ablation
  fi
  for cue in "${cues[@]}"; do
    label=${cue%%-*}
    run "${corpus[@]}" --seeds 1 --task "$label" --split study --without-cue "$cue"
    [[ $label == strategy ]] && continue  # its only cue; which hands hold is the strategy itself
    off=()
    for other in "${cues[@]}"; do
      [[ $other == "$label"-* && $other != "$cue" ]] && off+=(--without-cue "$other")
    done
    run "${corpus[@]}" --seeds 1 --task "$label" --split study "${off[@]}"
  done
}

case "$part" in
  calibration) calibration ;;
  generalisation) generalisation ;;
  baselines) baselines ;;
  ablation) ablation ;;
  all) calibration; generalisation; baselines; ablation ;;
  *) echo "unknown part $part" >&2; exit 2 ;;
esac
echo "wrote docs/results/classifier-*.jsonl" >&2
