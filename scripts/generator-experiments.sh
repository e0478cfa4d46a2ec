#!/usr/bin/env bash
# The study's generator experiments (report 6.2-6.3; docs/results-history.md,
# "The study's generator experiments"), on the default simulated corpus with
# participants P03, P05 and P08 held out, the reference networks and the
# study's losses (no matching-aware critic, auxiliary classifier or foot
# loss; marker output):
#   dcgan         DCGAN, unconditional, one discriminator batch per generator step
#   wgan-gp       WGAN-GP, unconditional, n_critic 15 (the study's schedule)
#   wgan-gp-bn    the same with batch norm in the generator
#   cond-wgan-gp  conditional WGAN-GP (weight, balance), n_critic 15
# Each trains for --epochs (default 40; the study ran 50-200) into
# build/generator-experiments/<name> (training.log: the curves), is plotted
# into docs/img/experiment-<name>.png and evaluated on the held-out
# participants (docs/results/experiment-<name>.json; 300 motions, 1
# recognizer seed; the conditional run also the study's conditional claims
# through models/classifier-strategy). Runs go two at a time, each with
# --threads (default 0: all cores; the figures in docs/results-history.md ran so).
#   scripts/generator-experiments.sh [--threads N] [--build DIR] [--epochs E] [--only NAME]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
epochs=40
only=""
rest=()
while (($#)); do
  case "$1" in
    --epochs) epochs=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    *) rest+=("$1"); shift ;;
  esac
done
set -- "${rest[@]+"${rest[@]}"}"
source scripts/lab-options.sh
work=build/generator-experiments
mkdir -p "$work" docs/img docs/results

declare -A flags=(
  [dcgan]="--variant dcgan --unconditional --n-critic 1"
  [wgan-gp]="--variant wgan-gp --unconditional --n-critic 15"
  [wgan-gp-bn]="--variant wgan-gp-bn --unconditional --n-critic 15"
  [cond-wgan-gp]="--variant wgan-gp --n-critic 15"
)

run() {
  local name=$1 out="$work/$1"
  rm -rf "$out"
  # shellcheck disable=SC2086
  "$lab" train generator --epochs "$epochs" ${flags[$name]} --seed 1 --threads "$threads" --out "$out" \
    > "$work/$name.train.log" 2>&1
  local columns=wasserstein,critic_loss,generator_loss,gradient_penalty
  [[ $name == dcgan ]] && columns=critic_loss,generator_loss
  local log
  log=$(ls "$out"/*/training.log | tail -1)
  "$lab" plot training "$log" --columns "$columns" --out "docs/img/experiment-$name.png"
  local claims=()
  [[ $name == cond-* ]] && claims=(--strategy-model models/classifier-strategy)
  "$lab" eval generator --model "$out" --count 300 --recognizer-seeds 1 --threads "$threads" "${claims[@]}" --json \
    > "docs/results/experiment-$name.json" 2> "$work/$name.eval.log"
  echo "$name: done ($(grep -v '^#' "$log" | tail -1))"
}

names=(dcgan wgan-gp wgan-gp-bn cond-wgan-gp)
[[ -n $only ]] && names=("$only")
pids=()
for name in "${names[@]}"; do
  run "$name" &
  pids+=($!)
  if ((${#pids[@]} == 2)); then
    wait "${pids[0]}" "${pids[1]}"
    pids=()
  fi
done
((${#pids[@]} == 0)) || wait "${pids[@]}"
