#!/usr/bin/env bash
# Trains the generator with scene inputs and the bowl's size in its
# condition, models/generator-cond version 17 (docs/results-history.md,
# "Generator between skating and standing, round 11"), on the default
# corpus with varied scenes, participants P03, P05 and P08 held out for
# validation and the trials near the held-out scene grid dropped
# (held_out_scene_grid.h): the study-layout recipe (n_critic 5, auxiliary
# cell classifier 0.5, rigid-reach output, scale augmentation about the
# floor, 0.95-1.05) with a light foot-contact loss (0.1: more kept the feet
# from stepping), plus the condition weight, balance and size, the scene
# inputs, the scene loss (40), the scene height loss (160), the torso
# clearance loss (0.3), the roughness loss (3) and the speed loss (2), 100
# epochs, one thread (30 minutes beside a second run). Then publishes it
# into models/generator-cond with its duration model refitted, the bowl-end
# warp on and the size defaulting to the training trials' most common,
# evaluated on the held-out participants (evaluation.json);
# a generator folder with versions takes it as a candidate
# (docs/operations.md).
#   scripts/train-scene-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
work=build/gen-legs-run/t
rm -rf "$work"
"$lab" train generator --scenes varied --condition weight,balance,size --scene-inputs --scene-weight 40 \
  --scene-height-weight 160 --clearance-weight 0.3 --roughness-weight 3 --speed-weight 2 \
  --epochs 100 --n-critic 5 --mismatch-weight 0 --aux-classifier-weight 0.5 --output rigid-reach --foot-contact-weight 0.1 \
  --scale-centre floor --scale-spread 0.05 --seed 1 --threads 1 --out "$work"  # the weights depend on the thread count
"$lab" publish generator --model "$work" --scenes varied --refit-durations --bowl-end-warp --label-defaults --count 600 \
  --threads "$threads" --out models/generator-cond
