#!/usr/bin/env bash
# qs-train --eval-every on a tiny preset with real processes (loopback DDS): every second update's
# checkpoint is evaluated on the validation worlds by qs-eval at niceness 19; each result is a
# file in validation/, the learner reports it in metrics.jsonl, and the best policy so far is a
# model folder in best/ that qs-eval reads. Bad combinations are refused before anything starts.
#   eval_every_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

domain=$(( 30 + $$ % 150 ))
cat > "$work/tiny.pbtxt" <<EOF
run_id: "tiny"
scenario { preset: "single-room" }
env { max_steps: 20 }
network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 action_features: 8 lstm_hidden: 16 head_hidden: 8 }
ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 }
storage { record_rollouts: false }
transport { domain_id: $domain heartbeat_period_s: 0.2 }
EOF
train() { "$bin/qs-train" --config "$work/tiny.pbtxt" --runs-dir "$work/runs" --actors 1 "$@"; }

# Refused in one line, nothing started: not a multiple of the checkpoints, too many episodes,
# validation worlds on the evaluation worlds.
if train --env-steps 256 --checkpoint-every 2 --eval-every 3 > "$work/bad.log" 2>&1; then fail "--eval-every 3 with checkpoints every 2 was accepted"; fi
grep -q -- "--eval-every 3: must be a multiple of --checkpoint-every 2" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
if train --env-steps 256 --eval-every 10 --eval-episodes 201 > "$work/bad.log" 2>&1; then fail "201 episodes of 200 validation worlds accepted"; fi
grep -q -- "--eval-episodes" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
if train --env-steps 256 --set seeds.validation_base=101 > "$work/bad.log" 2>&1; then fail "validation on the evaluation worlds accepted"; fi
grep -q "seeds.validation_base = 101: must not overlap the evaluation worlds 1..200" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
[ ! -e "$work/runs/tiny/checkpoints" ] || fail "a refused run left a run folder"

# A long run, evaluated every 2nd update on 3 validation worlds, stopped (Ctrl-C's SIGTERM) once
# the learner has reported a result in its metrics: the tiny network trains faster than qs-eval
# starts, so the test waits for that, not for a number of updates.
"$bin/qs-train" --config "$work/tiny.pbtxt" --runs-dir "$work/runs" --actors 1 --env-steps 1000000 --checkpoint-every 2 \
  --eval-every 2 --eval-episodes 3 --seed 7 --run long > "$work/long.log" 2>&1 &
pid=$!
run="$work/runs/long"
for _ in $(seq 1200); do
  grep -q '"validation":{"policy_version":"' "$run/metrics.jsonl" 2>/dev/null && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
kill -TERM $pid 2>/dev/null || true
wait $pid || true
grep -q '"validation":{"policy_version":"' "$run/metrics.jsonl" || { cat "$work/long.log"; fail "no validation in metrics.jsonl within 120 s"; }
grep -q "qs-train: validation v2 (128 env steps, 3 episodes, sampled)" "$work/long.log" || { cat "$work/long.log"; fail "no validation line for v2"; }
s="$run/validation/v$(printf %012d 2)/validation-single-room/summary.json"
grep -q '"episodes": 3' "$s" || fail "$s is not 3 episodes"
grep -q '"first_seed": 60001' "$s" || fail "$s is not on the validation worlds"
[ ! -e "$run/validation/v$(printf %012d 2)/weights.pb" ] || fail "the evaluated weights of v2 were kept beside best/"
# best/ is a model folder: its weights, the run's config, and the result that made it best.
for f in weights.pb config.pbtxt validation.json; do [ -s "$run/best/$f" ] || fail "no best/$f"; done
grep -q '"best": true' "$run/best/validation.json" || fail "best/validation.json is not a best result"
grep -q "  best         $run/best" "$work/long.log" || { cat "$work/long.log"; fail "the summary does not name best/"; }
"$bin/qs-eval" --policy "$run/best" --episodes 2 --media 0 --no-plots --threads 1 --out "$work/eval" > "$work/eval.log" 2>&1 ||
  { cat "$work/eval.log"; fail "qs-eval could not read best/"; }

# A run that finishes: the last checkpoint's evaluation is waited for before qs-train exits.
train --env-steps 256 --checkpoint-every 2 --eval-every 2 --eval-episodes 3 --seed 7 > "$work/train.log" 2>&1 ||
  { cat "$work/train.log"; fail "the training failed"; }
run="$work/runs/tiny"
[ -s "$run/validation/v$(printf %012d 4).pb" ] || { cat "$work/train.log"; fail "the last checkpoint (v4) was not evaluated"; }
# --seed set the run's three streams.
grep -q "init_seed: 7" "$run/config.pbtxt" && grep -q "train_base: 7000000" "$run/config.pbtxt" ||
  fail "--seed 7 is not in the run's config"
echo "ok"
