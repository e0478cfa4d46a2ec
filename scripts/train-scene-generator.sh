#!/usr/bin/env bash
# Trains the generator with scene inputs and the bowl's size in its
# condition, models/generator-cond version 24 (docs/results-history.md,
# "Generator with real peaks and planted toes, round 22"), on the
# default corpus with varied scenes, participants P03, P05 and P08 held out
# for validation and the trials near the held-out scene grid dropped
# (held_out_scene_grid.h): the study-layout recipe (n_critic 5, auxiliary
# cell classifier 0.5, rigid-reach output, scale augmentation about the
# floor, 0.95-1.05) with the swing-lift loss (10: moving toes lift), plus
# the condition weight, balance and size, the scene inputs, the scene loss
# (40), the scene height loss (160), the torso clearance loss (0.3), the
# roughness loss (3) and the speed loss (2), one thread, in stages each
# resumed from the one before's per-epoch checkpoint:
#   epochs   1-100  foot-contact loss 0.1 (more from the start keeps the feet from stepping)
#   epochs 101-150  0.1, the auxiliary classifier and the draws afresh (--fresh-auxiliary-and-draws)
#   epochs 151-200  0.1, afresh again
#   epochs 201-250  0.2, afresh again
#   epochs 251-300  0.3, resumed exactly
#   epochs 301-350  0.5, resumed exactly
#   epochs 351-400  0.5 and the peak speed loss (2), resumed exactly
#   epochs 401-450  0.8, peak speed 2, resumed exactly
#   epochs 451-500  1.2, peak speed 2, resumed exactly
# (about 105 minutes alone). Then publishes it into models/generator-cond with
# its duration model refitted, the bowl-end warp on and the size defaulting
# to the training trials' most common, evaluated on the held-out
# participants (evaluation.json), the earlier stages' logs appended to its
# training.log; a generator folder with versions takes it as a candidate
# (docs/operations.md).
#   scripts/train-scene-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
work=build/gen-scene-run
rm -rf "$work"
recipe=(--scenes varied --condition weight,balance,size --scene-inputs --scene-weight 40
  --scene-height-weight 160 --clearance-weight 0.3 --roughness-weight 3 --speed-weight 2
  --n-critic 5 --mismatch-weight 0 --aux-classifier-weight 0.5 --output rigid-reach
  --swing-lift-weight 10 --scale-centre floor --scale-spread 0.05 --seed 1 --threads 1)  # the weights depend on the thread count
# stage: name, epochs, foot-contact weight, peak speed weight, how it resumes from the stage before
stages=("1 100 0.1 0 -" "2 50 0.1 0 fresh" "3 50 0.1 0 fresh" "4 50 0.2 0 fresh" "5 50 0.3 0 exact" "6 50 0.5 0 exact"
  "7 50 0.5 2 exact" "8 50 0.8 2 exact" "9 50 1.2 2 exact")
previous=""
for stage in "${stages[@]}"; do
  read -r name epochs contact peak resume <<<"$stage"
  from=()
  [[ $resume != - ]] && from=(--resume "$previous/training.ckpt")
  [[ $resume == fresh ]] && from+=(--fresh-auxiliary-and-draws)
  "$lab" train generator "${recipe[@]}" --epochs "$epochs" --foot-contact-weight "$contact" --peak-speed-weight "$peak" \
    "${from[@]}" --out "$work/$name"
  previous=$work/$name
done
"$lab" publish generator --model "$previous" --scenes varied --refit-durations --bowl-end-warp --label-defaults \
  --count 600 --threads "$threads" --out models/generator-cond
published=$(find models/generator-cond -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -1)
{
  for name in 8 7 6 5 4 3 2 1; do
    echo "# the training log of stage $name ($work/$name/training.ckpt), which the stage after it resumed from:"
    cat "$work/$name/1/training.log"
  done
} >> "models/generator-cond/$published/training.log"
