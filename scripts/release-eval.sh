#!/usr/bin/env bash
# The release evaluation of a shipped model: the only use of the sealed
# test corpus (core/sim/corpus.h: its own seed, 13 participants no other
# corpus has, varied scenes). Run once per shipped model version, after every
# choice about that model has been made on validation; nothing is chosen
# after it. Appends one line to docs/results/release-log.jsonl: the commit,
# the model folder and version, the time and every figure of
#  - a generator (models/generator-*): `motion-lab eval generator --json`
#    against all of the sealed corpus's participants (the model's own
#    training participants as the reference);
#  - a classifier (models/classifier-TASK[-SET]): `motion-lab eval
#    classifier --json` on every trial of the sealed corpus, simulated as the
#    folder's point set (kinect-v2, mediapipe-pose: at 30 Hz with the default
#    tracker effects) for a tracker's model.
#
#   scripts/release-eval.sh [--model models/generator-cond] [--version N] [--threads N] [--build DIR]
#   scripts/release-eval.sh --model models/classifier-balance-kinect-v2 --version 1
#
# --version defaults to the folder's newest version. A version already in the
# log is refused. The training corpus is the default corpus with varied
# scenes (the one a scene generator is trained on).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
model=models/generator-cond
version=
rest=()
while (($#)); do
  case "$1" in
    --model) model=$2; shift 2 ;;
    --version) version=$2; shift 2 ;;
    *) rest+=("$1"); shift ;;
  esac
done
set -- "${rest[@]+"${rest[@]}"}"
source scripts/lab-options.sh
if [[ -z "$version" ]]; then
  version=$(find "$model" -mindepth 1 -maxdepth 1 -type d -regex '.*/[0-9]+' -printf '%f\n' | sort -n | tail -1)
fi
[[ -f "$model/$version/model.ckpt" ]] || { echo "release-eval: no $model/$version/model.ckpt" >&2; exit 2; }
log=${MOTION_RELEASE_LOG:-docs/results/release-log.jsonl}  # the variable is for the script's own test
touch "$log"
if python3 - "$log" "$model" "$version" <<'PY'
import json, sys
log, model, version = sys.argv[1], sys.argv[2], int(sys.argv[3])
for line in open(log):
    if line.strip():
        e = json.loads(line)
        if e["model"] == model and e["version"] == version:
            sys.exit(0)
sys.exit(1)
PY
then
  echo "release-eval: $model version $version is already in $log (the sealed corpus is evaluated once per version)" >&2
  exit 3
fi
out=$(mktemp)
trap 'rm -f "$out"' EXIT
case "$(basename "$model")" in
  classifier-*-kinect-v2) point_set=(--point-set kinect-v2) ;;
  classifier-*-mediapipe-pose) point_set=(--point-set mediapipe-pose) ;;
  *) point_set=() ;;
esac
if [[ "$(basename "$model")" == classifier-* ]]; then
  MOTION_RELEASE_EVAL=1 "$lab" eval classifier --model "$model/$version/model.ckpt" --corpus sealed --scenes varied \
    "${point_set[@]+"${point_set[@]}"}" --threads "$threads" --json > "$out"
else
  MOTION_RELEASE_EVAL=1 "$lab" eval generator --model "$model/$version" --scenes varied --unseen-corpus sealed \
    --count 600 --threads "$threads" --json > "$out"
fi
python3 - "$log" "$model" "$version" "$out" "$(git rev-parse HEAD)" "$(git status --porcelain -- . ":(exclude)$log" | wc -l)" <<'PY'
import datetime, json, sys
log, model, version, path, commit, dirty = sys.argv[1:7]
entry = {"time": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
         "commit": commit, "uncommitted_changes": int(dirty) > 0, "model": model, "version": int(version),
         "corpus": "sealed (seed 16180339, 13 participants, varied scenes)",
         "evaluation": json.load(open(path))}
with open(log, "a") as f:
    f.write(json.dumps(entry, sort_keys=True) + "\n")
e = entry["evaluation"]
print(f"release-eval: {model} version {version} at {commit[:10]} appended to {log}")
if "accuracy" in e:
    print(f"  accuracy on the sealed corpus: {e['accuracy']:.3f} over {e['n']} trials ({e['rejected_trials']} refused)")
if "scene" in e:
    s = e["scene"]["held_out"]
    print(f"  bowl end error on the sealed corpus: median {s['end_error_median_m']:.3f} m, p95 {s['end_error_p95_m']:.3f} m")
PY
