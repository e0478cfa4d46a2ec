#!/usr/bin/env bash
# The real binaries over loopback, as users run them: motiond on the bundled
# model repository (a copy), driven by motionctl. Checks health, models,
# generate in every format, skeleton animations included (and that the same
# request gives the same bytes), classify of a recorded trial, errors and
# their exit codes, the bearer token, a generator trained through Train and
# then served, a cancelled train (served model untouched), a published train
# refused by the promotion gate and a rollback, the metrics endpoint, JSON
# logs, TLS, and a clean SIGTERM.
#   tests/service/loopback_test.sh MOTIOND MOTIONCTL MOTION_LAB MODELS_DIR
set -euo pipefail
motiond=$1 motionctl=$2 lab=$3 models=$4
root=$(cd "$(dirname "$0")/../.." && pwd)
dir=$(mktemp -d)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do { kill -9 "$p" && wait "$p"; } 2>/dev/null || true; done
  rm -rf "$dir"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$dir"/*.log; do [[ -f $f ]] && { echo "--- $f" >&2; tail -n 30 "$f" >&2; }; done
  exit 1
}

# shellcheck source=scripts/ports-lib.sh
source "$root/scripts/ports-lib.sh"

# expect_exit CODE CMD...: runs CMD, fails unless it exits with CODE.
expect_exit() {
  local want=$1 rc=0
  shift
  "$@" >"$dir/out" 2>"$dir/err" || rc=$?
  ((rc == want)) || fail "expected exit $want, got $rc from: $* (stderr: $(cat "$dir/err"))"
}

wait_healthy() {  # ADDR [motionctl flags...]
  local addr=$1
  shift
  for _ in $(seq 1 240); do
    "$motionctl" --addr "$addr" --deadline 2 "$@" health >/dev/null 2>&1 && return 0
    sleep 0.25
  done
  fail "motiond at $addr never became SERVING"
}

# serve LOG FLAGS...: starts motiond with FLAGS on a free gRPC port and a free
# metrics port, and again on others when a port was taken between the check and
# motiond's bind (it then exits with "cannot listen"); waits until it listens.
# Sets port, mport and server.
serve() {
  local log=$1 attempt
  shift
  for attempt in 1 2 3 4 5; do
    read -r port mport < <(free_ports 2)
    "$motiond" --listen "127.0.0.1:$port" --metrics-listen "127.0.0.1:$mport" "$@" >"$log" 2>&1 &
    server=$!
    pids+=("$server")
    for _ in $(seq 1 240); do
      grep -q "motiond listening" "$log" && return 0
      kill -0 "$server" 2>/dev/null || break
      sleep 0.25
    done
    grep -q "cannot listen" "$log" || fail "motiond did not start listening (attempt $attempt)"
  done
  fail "motiond found no free port in 5 attempts"
}

# ---- a copy of the bundled models, so Train and reload touch nothing in the checkout
mkdir -p "$dir/models"
cp -r "$models"/. "$dir/models/"
rm -f "$dir"/models/*/training.ckpt
echo "s3cret-token" >"$dir/token"

serve "$dir/motiond.log" --model-root "$dir/models" --auth-token-file "$dir/token" --threads 2 --log-json --grace 5
addr="127.0.0.1:$port"
wait_healthy "$addr"
ctl=("$motionctl" --addr "$addr" --deadline 60)

# ---- models
"${ctl[@]}" models >"$dir/models.txt" || fail "models"
for m in classifier-weight classifier-balance classifier-strategy generator-cond; do
  grep -q "$m" "$dir/models.txt" || fail "models lacks $m: $(cat "$dir/models.txt")"
done

# ---- generate: every format, the same request gives the same bytes
for format in csv c3d json bvh glb skeleton; do
  "${ctl[@]}" generate --weight heavy --balance balanced --seed 42 --count 2 --out "$dir/gen-$format" \
    --format "$format" >/dev/null 2>"$dir/err" || fail "generate --format $format: $(cat "$dir/err")"
  files=("$dir/gen-$format"/*)
  ((${#files[@]} == 2)) || fail "generate --format $format wrote ${#files[@]} files, expected 2"
  [[ -s ${files[0]} ]] || fail "empty ${files[0]}"
done
# The server's character animations: a BVH hierarchy from the rig's root, a glTF binary, the skeleton as JSON;
# and one at 60 fps in place for a 1.80 m character.
[[ $(head -c 19 "$dir/gen-bvh/motion_0000.bvh") == $'HIERARCHY\nROOT root' ]] || fail "generate --format bvh: no BVH"
[[ $(head -c 4 "$dir/gen-glb/motion_0000.glb") == glTF ]] || fail "generate --format glb: no glTF binary"
grep -q '"name": "leftHand"' "$dir/gen-skeleton/motion_0000.skeleton.json" || fail "generate --format skeleton: no rig"
"${ctl[@]}" generate --weight heavy --balance balanced --seed 42 --out "$dir/gen-60" --format bvh --fps 60 --in-place \
  --height 1.80 >/dev/null 2>"$dir/err" || fail "generate --fps 60 --in-place --height 1.80: $(cat "$dir/err")"
grep -q '^Frame Time: 0.0166666667$' "$dir/gen-60/motion_0000.bvh" || fail "generate --fps 60: not 60 fps"
"${ctl[@]}" generate --weight heavy --balance balanced --out "$dir/gen-bad" --format glb --fps 300 >/dev/null \
  2>"$dir/err" && fail "generate --fps 300 succeeded"
grep -q "animation.frame_rate_hz: must be in \[24, 240\] Hz" "$dir/err" || fail "generate --fps 300: $(cat "$dir/err")"
"${ctl[@]}" generate --weight heavy --balance balanced --seed 42 --count 2 --out "$dir/gen-again" --format csv \
  >/dev/null 2>&1 || fail "second generate"
diff -r "$dir/gen-csv" "$dir/gen-again" >/dev/null || fail "the same Generate request gave different motions"
"${ctl[@]}" generate --weight heavy --balance balanced --seed 43 --count 1 --out "$dir/gen-other" --format csv \
  >/dev/null 2>&1 || fail "generate seed 43"
first_csv=("$dir/gen-csv"/*)
other_csv=("$dir/gen-other"/*)
! cmp -s "${first_csv[0]}" "${other_csv[0]}" || fail "seeds 42 and 43 gave the same motion"
# A latent truncation other than the model's default changes the motion, the same way every time.
for run in 1 2; do
  "${ctl[@]}" generate --weight heavy --balance balanced --seed 42 --count 1 --truncation 0.3 \
    --out "$dir/gen-trunc-$run" --format csv >/dev/null 2>"$dir/err" || fail "generate --truncation: $(cat "$dir/err")"
done
diff -r "$dir/gen-trunc-1" "$dir/gen-trunc-2" >/dev/null || fail "the same truncated request gave different motions"
trunc_csv=("$dir/gen-trunc-1"/*)
! cmp -s "${first_csv[0]}" "${trunc_csv[0]}" || fail "--truncation 0.3 gave the default motion"

# ---- generate --render: a stick-figure filmstrip beside each motion
"${ctl[@]}" generate --weight heaviest --balance unbalanced --seed 3 --count 1 --out "$dir/gen-render" \
  --format json --render png --view side >/dev/null 2>"$dir/err" || fail "generate --render: $(cat "$dir/err")"
[[ -s $dir/gen-render/motion_0000.json ]] || fail "generate --render wrote no motion"
[[ $(head -c 8 "$dir/gen-render/motion_0000.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
  fail "generate --render png wrote no PNG"

# ---- classify a recorded trial (a simulated Vicon CSV) and a generated one
"$lab" synth --out "$dir/corpus" --participants 1 --seed 5 >/dev/null 2>&1 || fail "motion-lab synth"
trials=("$dir"/corpus/P*.csv)
"${ctl[@]}" classify "${trials[0]}" "${first_csv[0]}" >"$dir/classify.txt" 2>"$dir/err" ||
  fail "classify: $(cat "$dir/err")"
for task in weight balance strategy; do
  grep -q "$task" "$dir/classify.txt" || fail "classify output lacks $task: $(cat "$dir/classify.txt")"
done
# A version or label by name: version 1 of every classifier (bundled, not serving under latest) is NOT_FOUND
# naming the serving versions; version 2 answers.
expect_exit 8 "${ctl[@]}" classify --model-version 1 "${trials[0]}"
grep -q "version 1 is not serving (serving versions 2" "$dir/err" || fail "NOT_FOUND lacks the serving versions: $(cat "$dir/err")"
expect_exit 8 "${ctl[@]}" generate --weight heavy --balance balanced --model-label canary --out "$dir/gen-canary"
"${ctl[@]}" classify --task weight --model-version 2 --json "${trials[0]}" >"$dir/classify-v2.json" 2>"$dir/err" ||
  fail "classify --model-version 2: $(cat "$dir/err")"
grep -q '"version":2' "$dir/classify-v2.json" || fail "classify --model-version 2 answered: $(cat "$dir/classify-v2.json")"

# ---- watch: a simulated session (4 trials in a row) as a live ClassifyStream at 40x real time finds its
# carries (a detection overlapping its true carry by half); --follow streams frames from stdin
"$lab" synth --sessions --out "$dir/sessions" --participants 1 --seed 5 --session-trials 4 >/dev/null 2>&1 ||
  fail "motion-lab synth --sessions"
session=("$dir"/sessions/*_session.csv)
carries=("$dir"/sessions/*_session.carries.csv)
"${ctl[@]}" watch "${session[0]}" --speed 40 --json >"$dir/watch.jsonl" 2>"$dir/err" || fail "watch: $(cat "$dir/err")"
want=$(($(wc -l <"${carries[0]}") - 1))
got=$(grep -c '"event":"finished"' "$dir/watch.jsonl" || true)
((want == 4 && got == want)) || fail "watch found $got carries, the session has $want: $(cat "$dir/watch.jsonl")"
grep -q '"event":"estimate"' "$dir/watch.jsonl" || fail "watch printed no estimate"
"$root/scripts/carry-detection-score.py" --min-precision 1 --min-recall 1 "${carries[0]}" "$dir/watch.jsonl" \
  >"$dir/score.txt" || fail "watch's carries do not match the session's: $(cat "$dir/score.txt")"
python3 - >"$dir/follow.txt" <<'PY'
import json, math
names = ["LFHD", "RFHD", "LBHD", "RBHD", "C7", "LSHO", "RSHO", "LASI", "RASI", "LPSI", "RPSI", "LHND", "RHND",
         "LTOE", "RTOE", "BOWL"]
body = {"LFHD": (-0.3, 0.08, 1.7), "RFHD": (-0.3, -0.08, 1.7), "LBHD": (-0.45, 0.08, 1.68), "RBHD": (-0.45, -0.08, 1.68),
        "C7": (-0.45, 0, 1.5), "LSHO": (-0.4, 0.2, 1.45), "RSHO": (-0.4, -0.2, 1.45), "LASI": (-0.3, 0.12, 1.0),
        "RASI": (-0.3, -0.12, 1.0), "LPSI": (-0.45, 0.06, 1.02), "RPSI": (-0.45, -0.06, 1.02),
        "LHND": (0, 0.12, 0.8), "RHND": (0, -0.12, 0.8), "LTOE": (-0.2, 0.1, 0.02), "RTOE": (-0.2, -0.1, 0.02),
        "BOWL": (0, 0, 0.8)}
print(json.dumps({"frame_rate_hz": 100, "marker_names": names}))
for f in range(600):
    t = f / 100
    u = min(max((t - 1.0) / 2.5, 0), 1)
    x = 1.5 * (10 * u**3 - 15 * u**4 + 6 * u**5)
    row = []
    for n in names:
        bx, by, bz = body[n]
        row += [bx + x + 0.001 * math.sin(7 * f + len(n)), by, bz + 0.001 * math.cos(5 * f)]
    print(",".join(f"{v:.5f}" for v in row))
PY
"${ctl[@]}" watch --follow --json <"$dir/follow.txt" >"$dir/follow.jsonl" 2>"$dir/err" ||
  fail "watch --follow: $(cat "$dir/err")"
grep -q '"event":"finished"' "$dir/follow.jsonl" || fail "watch --follow found no carry: $(cat "$dir/follow.jsonl")"

# ---- a body tracker's recording: classify and watch it as Kinect v2 joints (the kinect-v2 classifiers answer)
"$lab" synth --out "$dir/kinect" --point-set kinect-v2 --participants 1 --seed 5 >/dev/null 2>&1 ||
  fail "motion-lab synth --point-set kinect-v2"
kinect=$(find "$dir/kinect" -name 'P01_*.csv' | sort | head -1)
"${ctl[@]}" classify --point-set kinect-v2 --json "$kinect" >"$dir/kinect.json" 2>"$dir/err" ||
  fail "classify --point-set kinect-v2: $(cat "$dir/err")"
grep -q '"classifier-weight-kinect-v2"' "$dir/kinect.json" || fail "a Kinect recording was not read by the kinect-v2 models: $(cat "$dir/kinect.json")"
"${ctl[@]}" watch --point-set kinect-v2 --speed 40 --json "$kinect" >"$dir/kinect-watch.jsonl" 2>"$dir/err" ||
  fail "watch --point-set kinect-v2: $(cat "$dir/err")"
grep -q '"event":"finished"' "$dir/kinect-watch.jsonl" || fail "watch --point-set found no carry: $(cat "$dir/kinect-watch.jsonl")"
if "${ctl[@]}" classify --point-set kinect "$kinect" >/dev/null 2>"$dir/err"; then fail "an unknown point set was accepted"; fi
grep -q "unknown point set 'kinect'" "$dir/err" || fail "unclear refusal of an unknown point set: $(cat "$dir/err")"

# ---- bench: closed loop, open loop at a fixed rate (exactly the schedule), the transport alone
for method in generate classify health; do
  "${ctl[@]}" bench --method "$method" --workers 2 --duration 0.5 >"$dir/bench.txt" 2>"$dir/err" ||
    fail "bench --method $method: $(cat "$dir/err")"
  grep -q "closed loop, .* ok, 0 failed" "$dir/bench.txt" || fail "bench --method $method: $(cat "$dir/bench.txt")"
  grep -q "latency ms: p50 .* p99 " "$dir/bench.txt" || fail "bench prints no percentiles: $(cat "$dir/bench.txt")"
done
"${ctl[@]}" bench --method generate --workers 2 --duration 1 --rate 40 >"$dir/bench.txt" 2>"$dir/err" ||
  fail "bench --rate: $(cat "$dir/err")"
grep -q "open loop at 40 /s, .*: 40 ok, 0 failed" "$dir/bench.txt" || fail "bench --rate 40: $(cat "$dir/bench.txt")"

# ---- errors: distinct exit codes, messages naming the field
expect_exit 4 "${ctl[@]}" generate --weight feather --balance balanced --out "$dir/bad"
grep -q "weight" "$dir/err" || fail "the invalid-label message does not name the field: $(cat "$dir/err")"
expect_exit 4 "${ctl[@]}" generate --weight heavy --balance balanced --truncation 0.01 --out "$dir/bad"
grep -q "truncation: must be 0 (no truncation) or in \[0.1, 10\]" "$dir/err" ||
  fail "the bad-truncation message does not name the field and limits: $(cat "$dir/err")"
echo "not a trial" >"$dir/garbage.csv"
expect_exit 2 "${ctl[@]}" classify "$dir/garbage.csv"
expect_exit 6 "${ctl[@]}" reload
expect_exit 6 "${ctl[@]}" --token wrong reload
expect_exit 0 "${ctl[@]}" --token-file "$dir/token" reload
expect_exit 3 "$motionctl" --addr "127.0.0.1:$(free_ports 1)" --deadline 2 health
# motiond's own flags: a value out of range is refused naming the flag; the default arenas are logged.
expect_exit 105 "$motiond" --model-root "$dir/models" --malloc-arenas -1
grep -q -- "--malloc-arenas" "$dir/err" || fail "the flag error does not name --malloc-arenas: $(cat "$dir/err")"
grep -q 'malloc arenas 2' "$dir/motiond.log" || fail "motiond did not log its malloc arenas"

# ---- train, cancelled with Ctrl-C: exits as cancelled, nothing published
versions_before=$(find "$dir/models" -name model.ckpt | sort)
"$motionctl" --addr "$addr" --token-file "$dir/token" train --target balance --participants 2 --epochs 10000 \
  --publish >"$dir/train.log" 2>&1 &
train=$!
for _ in $(seq 1 120); do
  grep -q "epoch [0-9]" "$dir/train.log" 2>/dev/null && break
  sleep 0.25
done
kill -INT "$train" 2>/dev/null || fail "motionctl train ended before it could be cancelled: $(tail -n 5 "$dir/train.log")"
rc=0
timeout 20 tail --pid="$train" -f /dev/null || fail "motionctl train did not exit after Ctrl-C"
wait "$train" || rc=$?
((rc == 9 || rc == 130)) || fail "cancelled train exited with $rc (train.log: $(tail -n 5 "$dir/train.log"))"
versions_after=$(find "$dir/models" -name model.ckpt | sort)
[[ $versions_before == "$versions_after" ]] || fail "a cancelled train changed the model repository: $(diff <(echo "$versions_before") <(echo "$versions_after"))"
wait_healthy "$addr"

# ---- a test training published at chance level does not replace the served model
served() { "${ctl[@]}" models | awk '$1 == "classifier-balance" {print $3}'; }
before=$(served)
"$motionctl" --addr "$addr" --token-file "$dir/token" train --target balance --participants 3 --epochs 4 \
  --split participants --held-out 1 --publish >"$dir/gate.json" 2>"$dir/gate.err" || fail "train --publish: $(tail -n 3 "$dir/gate.err")"
grep -q '"serving":false' "$dir/gate.json" || fail "the promotion gate let a 4-epoch model serve: $(cat "$dir/gate.json")"
grep -q 'refused: reference accuracy' "$dir/gate.json" || fail "the gate's refusal does not give the figures: $(cat "$dir/gate.json")"
[[ $(served) == "$before" ]] || fail "train --publish changed the served classifier-balance from $before to $(served)"
expect_exit 6 "$motionctl" --addr "$addr" models rollback classifier-balance  # needs the token
expect_exit 0 "$motionctl" --addr "$addr" --token-file "$dir/token" models rollback classifier-balance
[[ $(served) == v1 ]] || fail "rollback did not serve version 1 of classifier-balance: $(served)"

# ---- a generator trained through Train for 3 epochs, published into a new folder, then served by Generate
"$motionctl" --addr "$addr" --token-file "$dir/token" train --target generator --participants 2 --epochs 3 \
  --augment 1 --held-out 0 --batch 16 --n-critic 2 --output rigid-markers --model generator-svc --publish \
  >"$dir/gen-train.json" 2>"$dir/gen-train.err" || fail "train --target generator: $(tail -n 3 "$dir/gen-train.err")"
grep -q '"model":"generator-svc"' "$dir/gen-train.json" || fail "generator train: $(cat "$dir/gen-train.json")"
grep -q '"version":1' "$dir/gen-train.json" || fail "generator train did not publish version 1: $(cat "$dir/gen-train.json")"
grep -q "train \[.*epoch 3/3 W " "$dir/gen-train.err" || fail "generator train showed no epoch line: $(cat "$dir/gen-train.err")"
"${ctl[@]}" generate --model generator-svc --weight heavy --balance balanced --count 1 --out "$dir/gen-svc" \
  --format json >"$dir/gen-svc.txt" 2>"$dir/err" || fail "generate with the trained generator: $(cat "$dir/err")"
grep -q "from generator-svc version 1" "$dir/gen-svc.txt" || fail "generate answered: $(cat "$dir/gen-svc.txt")"

# ---- metrics
metrics=$(exec 3<>"/dev/tcp/127.0.0.1/$mport" && printf 'GET /metrics HTTP/1.0\r\nHost: x\r\n\r\n' >&3 && cat <&3)
for series in 'grpc_server_handled_total{grpc_code="OK",grpc_method="Generate"' \
  'grpc_server_handled_total{grpc_code="InvalidArgument",grpc_method="Generate"' \
  'grpc_server_handling_seconds_bucket' 'motion_generated_sequences_total' 'motion_classified_sequences_total' \
  'motion_model_info{model="generator-cond"'; do
  grep -qF "$series" <<<"$metrics" || fail "metrics lack $series: $(grep grpc_server_handled_total <<<"$metrics")"
done
generated=$(grep '^motion_generated_sequences_total' <<<"$metrics" | awk '{print $2}')
[[ ${generated%.*} -ge 9 ]] || fail "motion_generated_sequences_total is $generated, expected >= 9"

# ---- JSON logs: one object per line, request lines carry method and status
grep -q '"msg":"rpc id=[0-9]* method=Generate status=OK' "$dir/motiond.log" || fail "no JSON request line"
while IFS= read -r line; do
  [[ $line == '{"time":"'*'","level":"'*'","msg":"'*'"}' ]] || fail "not a JSON log line: $line"
done <"$dir/motiond.log"

# ---- SIGTERM: drains and exits 0
kill -TERM "$server"
rc=0
timeout 30 tail --pid="$server" -f /dev/null || fail "motiond did not stop within 30 s of SIGTERM"
wait "$server" || rc=$?
((rc == 0)) || fail "motiond exited with $rc on SIGTERM"

# ---- TLS: a self-signed certificate for localhost
if command -v openssl >/dev/null; then
  openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj "/CN=localhost" -addext "subjectAltName=DNS:localhost" \
    -keyout "$dir/key.pem" -out "$dir/cert.pem" >/dev/null 2>&1 || fail "openssl req"
  serve "$dir/motiond-tls.log" --model-root "$dir/models" --threads 1 --tls-cert "$dir/cert.pem" \
    --tls-key "$dir/key.pem"
  tport=$port
  wait_healthy "localhost:$tport" --ca "$dir/cert.pem"
  expect_exit 0 "$motionctl" --addr "localhost:$tport" --ca "$dir/cert.pem" generate --weight heaviest \
    --balance unbalanced --seed 1 --out "$dir/gen-tls"
  expect_exit 3 "$motionctl" --addr "localhost:$tport" --deadline 3 health  # plaintext to a TLS port
else
  fail "openssl is needed for the TLS check (scripts/install-deps.sh installs it)"
fi
echo "loopback test passed"
