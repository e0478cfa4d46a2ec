#!/usr/bin/env bash
# Trains the generator with scene inputs and the bowl's size in its
# condition, models/generator-cond version 19 (docs/results-history.md,
# "Generator whose moving toes rise, with more epochs, round 16"), on the
# default corpus with varied scenes, participants P03, P05 and P08 held out
# for validation and the trials near the held-out scene grid dropped
# (held_out_scene_grid.h): the study-layout recipe (n_critic 5, auxiliary
# cell classifier 0.5, rigid-reach output, scale augmentation about the
# floor, 0.95-1.05) with a light foot-contact loss (0.1: more kept the feet
# from stepping) and the swing-lift loss (10: moving toes lift), plus the
# condition weight, balance and size, the scene inputs, the scene loss (40),
# the scene height loss (160), the torso clearance loss (0.3), the roughness
# loss (3) and the speed loss (2). 100 epochs, then twice 50 more, each
# resumed from the per-epoch checkpoint with the weights and both Adam
# states, the auxiliary classifier and the run's draws afresh
# (--fresh-auxiliary-and-draws; version 18 is the run after 150), one thread (about an hour beside a second run). Then
# publishes it into models/generator-cond with its duration model refitted,
# the bowl-end warp on and the size defaulting to the training trials' most
# common, evaluated on the held-out participants (evaluation.json), the
# earlier stages' logs appended to its training.log; a generator folder with
# versions takes it as a candidate (docs/operations.md).
#   scripts/train-scene-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
first=build/gen-lift-run/l100
second=build/gen-lift-run/l
work=build/gen-lift-run/n
rm -rf "$first" "$second" "$work"
recipe=(--scenes varied --condition weight,balance,size --scene-inputs --scene-weight 40
  --scene-height-weight 160 --clearance-weight 0.3 --roughness-weight 3 --speed-weight 2
  --n-critic 5 --mismatch-weight 0 --aux-classifier-weight 0.5 --output rigid-reach --foot-contact-weight 0.1
  --swing-lift-weight 10 --scale-centre floor --scale-spread 0.05 --seed 1 --threads 1)  # the weights depend on the thread count
"$lab" train generator "${recipe[@]}" --epochs 100 --out "$first"
"$lab" train generator "${recipe[@]}" --epochs 50 --resume "$first/training.ckpt" --fresh-auxiliary-and-draws --out "$second"
"$lab" train generator "${recipe[@]}" --epochs 50 --resume "$second/training.ckpt" --fresh-auxiliary-and-draws --out "$work"
"$lab" publish generator --model "$work" --scenes varied --refit-durations --bowl-end-warp --label-defaults --count 600 \
  --threads "$threads" --out models/generator-cond
published=$(find models/generator-cond -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -1)
{
  echo "# the training log of the checkpoint it resumed from ($second/training.ckpt, epochs 101-150; the 50 above are epochs 151-200):"
  cat "$second/1/training.log"
  echo "# the training log of the checkpoint that resumed from ($first/training.ckpt, epochs 1-100):"
  cat "$first/1/training.log"
} >> "models/generator-cond/$published/training.log"
