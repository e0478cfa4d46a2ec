#!/usr/bin/env bash
# End-to-end check of motion-lab as users run it: synthesise a small corpus,
# inspect a trial, convert it to C3D, JSON and back to CSV, train a classifier for one epoch, evaluate it with --json;
# publish classifiers into a model folder through the promotion gate, and stop one with Ctrl-C;
# train a generator for two critic steps, evaluate it, publish it with a new
# default truncation and refitted durations.
# Fails on any non-zero exit or missing JSON key.
#   tests/tools/motion_lab_smoke.sh MOTION_LAB_BINARY
set -euo pipefail
lab=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$lab" synth --out "$dir/corpus" --participants 2 --seed 3 2>/dev/null
# A glob, not `ls | head`: under pipefail, ls killed by SIGPIPE would fail the test at random.
trials=("$dir"/corpus/P*.csv)
test "${#trials[@]}" -eq 132
first=${trials[0]}
inspect=$("$lab" inspect "$first" --json)
for key in rate_hz frames markers gaps window; do
  grep -q "\"$key\"" <<<"$inspect" || { echo "inspect --json lacks $key: $inspect" >&2; exit 1; }
done
# convert: CSV -> C3D -> JSON -> CSV keeps frames and rate; inspect --json reports warnings.
"$lab" convert "$first" "$dir/t.c3d" >/dev/null
"$lab" convert "$dir/t.c3d" "$dir/t.json" >/dev/null
printf 'LFIN,LHND\n' >"$dir/aliases.txt"
"$lab" convert "$dir/t.json" "$dir/t.csv" --markers "$dir/aliases.txt" --units mm >/dev/null
c3d_json=$("$lab" inspect "$dir/t.c3d" --json)
back_json=$("$lab" inspect "$dir/t.csv" --json)
for key in frames rate_hz markers; do
  a=$(python3 -c "import json,sys; print(json.load(sys.stdin)['$key'])" <<<"$inspect")
  b=$(python3 -c "import json,sys; print(json.load(sys.stdin)['$key'])" <<<"$back_json")
  test "$a" = "$b" || { echo "convert changed $key: $a -> $b" >&2; exit 1; }
done
grep -q '"warnings": \[\]' <<<"$c3d_json" || { echo "inspect --json lacks warnings: $c3d_json" >&2; exit 1; }
if "$lab" convert "$first" "$dir/t.txt" 2>"$dir/err"; then
  echo "convert wrote a .txt" >&2
  exit 1
fi
grep -q "no known extension" "$dir/err"
"$lab" train classifier --data "$dir/corpus" --task balance --split lpo --held-out 1 --epochs 1 \
  --augment-factor 2 --out "$dir/model.ckpt" >/dev/null 2>&1
eval_json=$("$lab" eval classifier --model "$dir/model.ckpt" --data "$dir/corpus" --json 2>/dev/null)
for key in task classes n accuracy confusion; do
  grep -q "\"$key\"" <<<"$eval_json" || { echo "eval --json lacks $key: $eval_json" >&2; exit 1; }
done
grep -q '"task":"balance"' <<<"$eval_json"

# Into a model folder: the first version serves; the next goes through the
# promotion gate (no reference.json here: refused, stored unserved and
# labelled candidate) unless --force; a run stopped by Ctrl-C keeps its
# weights in interrupted.ckpt and publishes nothing unless --publish-interrupted.
cls="$dir/classifier-balance"
train_cls() {
  "$lab" train classifier --data "$dir/corpus" --task balance --split lpo --held-out 1 --augment none --out "$cls" "$@"
}
json_field() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval('d' + sys.argv[1]))" "$1"; }
train_cls --epochs 1 >/dev/null 2>&1
test -s "$cls/1/model.ckpt"
refused=$(train_cls --epochs 1 2>/dev/null)
test "$(json_field '["serving"]' <<<"$refused")" = False || { echo "gate did not refuse: $refused" >&2; exit 1; }
grep -q "no reference evaluation set" <<<"$refused"
test "$(json_field '["unserved"]' <"$cls/versions.json")" = "[2]"
test "$(json_field '["labels"]["candidate"]' <"$cls/versions.json")" = 2
forced=$(train_cls --epochs 1 --force 2>/dev/null)
test "$(json_field '["gate"]["forced"]' <<<"$forced")" = True || { echo "--force did not serve: $forced" >&2; exit 1; }
interrupt_cls() {
  # motion-lab itself in the background (not a function's subshell), so it gets the SIGINT.
  "$lab" train classifier --data "$dir/corpus" --task balance --split lpo --held-out 1 --augment none --out "$cls" \
    --epochs 100000 "$@" >"$dir/int.out" 2>"$dir/int.err" &
  local pid=$! i
  for i in $(seq 1 600); do
    grep -q "train balance" "$dir/int.err" 2>/dev/null && break
    sleep 0.1
  done
  sleep 1
  kill -INT "$pid"
  wait "$pid" || { echo "interrupted train classifier failed: $(tail -n 3 "$dir/int.err")" >&2; exit 1; }
}
interrupt_cls
test -s "$cls/interrupted.ckpt"
test ! -e "$cls/4" || { echo "an interrupted run was published" >&2; exit 1; }
test "$(json_field '["published"]' <"$dir/int.out")" = False
interrupt_cls --publish-interrupted
test -s "$cls/4/model.ckpt"

# The generator: a few critic steps, the evaluation at a chosen truncation, and
# publish with a new default truncation (a new version carrying its numbers).
"$lab" train generator --data "$dir/corpus" --held-out 1 --epochs 1 --n-critic 1 --augment-factor 1 \
  --max-critic-steps 2 --out "$dir/gen" >/dev/null 2>&1
test -s "$dir/gen/1/model.ckpt"
gen_json=$("$lab" eval generator --model "$dir/gen" --data "$dir/corpus" --count 12 --recognizer-epochs 1 \
  --recognizer-augment 1 --truncation 0.5 --json 2>/dev/null)
for key in fid_train fid_test accuracy diversity multimodality impossible_rate real real_train durations heldout_rmse_log; do
  grep -q "\"$key\"" <<<"$gen_json" || { echo "eval generator --json lacks $key: $gen_json" >&2; exit 1; }
done
grep -q '"truncation":0.5' <<<"$gen_json" || { echo "eval generator ignored --truncation: $gen_json" >&2; exit 1; }
grep -q '"real_train":{[^}]*"accuracy_balance"' <<<"$gen_json" ||
  { echo "eval generator --json lacks real_train accuracy_balance: $gen_json" >&2; exit 1; }
# eval recognizer folds the training participants: one is too few, and the error says so.
if "$lab" eval recognizer --model "$dir/gen" --data "$dir/corpus" --folds 2 --recognizer-epochs 1 \
  --recognizer-augment 1 --json >/dev/null 2>"$dir/err"; then
  echo "eval recognizer accepted a corpus of one training participant" >&2
  exit 1
fi
grep -q -- "--folds: cross_validate_recognizer: needs at least 3 participants, the trials have 1" "$dir/err" ||
  { cat "$dir/err" >&2; exit 1; }
if "$lab" eval generator --model "$dir/gen" --data "$dir/corpus" --truncation 0.01 >/dev/null 2>"$dir/err"; then
  echo "eval generator accepted --truncation 0.01" >&2
  exit 1
fi
grep -q -- "--truncation: must be 0 (no truncation) or in \[0.1, 10\]" "$dir/err"
if "$lab" publish generator --model "$dir/gen" --out "$dir/gen" --data "$dir/corpus" >/dev/null 2>"$dir/err"; then
  echo "publish generator without a change succeeded" >&2
  exit 1
fi
grep -q "nothing to change" "$dir/err"
"$lab" publish generator --model "$dir/gen" --out "$dir/gen" --truncation 0.5 --refit-durations --data "$dir/corpus" \
  --count 12 --recognizer-epochs 1 --recognizer-augment 1 >/dev/null 2>&1
grep -q "durations refitted on" "$dir/gen/2/training.log"
test -s "$dir/gen/2/model.ckpt"
grep -q '"truncation": 0.5' "$dir/gen/2/evaluation.json"
grep -q "default truncation 0 (none) -> 0.5" "$dir/gen/2/training.log"
grep -q "the training log of" "$dir/gen/2/training.log"
# A generator into a folder with versions is a candidate (no reference gate for generators).
test "$(json_field '["labels"]["candidate"]' <"$dir/gen/versions.json")" = 2
# The new default is what eval uses without --truncation; the folder alone is the version it serves (1:
# the candidate is unserved), whose default is still none.
grep -q '"truncation":0.5' <<<"$("$lab" eval generator --model "$dir/gen/2" --data "$dir/corpus" --count 12 \
  --recognizer-epochs 1 --recognizer-augment 1 --json 2>/dev/null)"
grep -Eq '"truncation":0(\.0)?[,}]' <<<"$("$lab" eval generator --model "$dir/gen" --data "$dir/corpus" --count 12 \
  --recognizer-epochs 1 --recognizer-augment 1 --json 2>/dev/null)"
echo "motion-lab smoke test passed"
