#!/usr/bin/env bash
# Trains the generator with scene inputs (docs/results-history.md, "Generator with
# scene inputs") on the default corpus with varied scenes, participants P03,
# P05 and P08 held out for validation: the served recipe (n_critic 5,
# auxiliary cell classifier 0.5, rigid-reach output, foot-contact loss 5,
# scale augmentation about the floor, 0.95-1.05) plus the scene inputs
# (--scene-inputs) and the scene loss (--scene-weight 20), 110 epochs, two
# threads. Then publishes it into a work folder, build/gen-scene-run/candidate,
# with its duration model refitted on the training split and evaluated on the
# held-out participants (evaluation.json, training.log), and measures the
# bowl's end against the scenes of the held-out participants (motion-lab eval
# scene). The model it made missed the publishing rule of docs/results-history.md
# ("Generator with scene inputs") and is not in models/generator-cond.
#   scripts/train-scene-generator.sh [--threads N] [--build DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lab-options.sh
out=build/gen-scene-run/candidate
work=build/gen-scene-run/out
rm -rf "$work" "$out"
"$lab" train generator --scenes varied --scene-inputs --scene-weight 20 --epochs 110 --n-critic 5 \
  --mismatch-weight 0 --aux-classifier-weight 0.5 --output rigid-reach --foot-contact-weight 5 --scale-centre floor \
  --scale-spread 0.05 --seed 1 --threads "$threads" --out "$work"
"$lab" publish generator --model "$work" --scenes varied --refit-durations --count 600 --threads "$threads" \
  --out "$out"
"$lab" eval scene --model "$out" --scenes varied --threads "$threads" --json
