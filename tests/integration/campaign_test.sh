#!/usr/bin/env bash
# deploy/workflows/campaign.sh with real processes on two tiny presets (loopback DDS): a campaign trains and
# evaluates every preset into one results folder; run again, it skips what is done; stopped with
# SIGTERM, it saves the interrupted preset's state; with --seeds, each preset is trained once per
# seed (with --set overriding a field of each fresh start) and the seeds' evaluations are pooled
# into its row; and with the run folders gone (a fresh machine
# with only the results folder) it goes on from that state by warm start to the budget. A results
# folder that holds files tracked by git (the committed study, models/ablations) is refused before
# anything starts, and nothing in it changes.
#   campaign_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

domain=$(( 30 + $$ % 150 ))
preset() {  # name, reward line
  cat > "$work/$1.pbtxt" <<EOF
run_id: "$1"
scenario { preset: "single-room" }
env { max_steps: 20 $2 }
network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 action_features: 8 lstm_hidden: 16 head_hidden: 8 }
ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 }
storage { record_rollouts: false }
transport { domain_id: $domain heartbeat_period_s: 0.2 }
EOF
}
preset base ""
preset nopenalty "reward { time_penalty: 0 }"
campaign() { bash "$src/deploy/workflows/campaign.sh" --bin "$bin" --runs-dir "$work/runs" --actors 1 --episodes 3 "$@"; }

# 1. Both presets to 128 env steps (2 updates), then 3 episodes each, in each mode.
campaign --out "$work/out" --budget 128 "$work/base.pbtxt" "$work/nopenalty.pbtxt" > "$work/first.log" 2>&1 ||
  { cat "$work/first.log"; fail "the campaign did not finish"; }
for name in base nopenalty; do
  for mode in argmax sampled; do
    s="$work/out/$name/eval/$name-128-$mode-single-room/summary.json"
    [ -f "$s" ] || { cat "$work/first.log"; fail "no $s"; }
    grep -q '"episodes": 3' "$s" || fail "$s does not hold 3 episodes"
    [ -f "$(dirname "$s")/trajectory.png" ] || fail "no trajectory picture beside $s"
    [ ! -e "$(dirname "$s")/episode.mp4" ] || fail "the campaign kept the evaluation video beside $s"
    [ -f "$(dirname "$s")/episodes.csv.gz" ] && [ ! -e "$(dirname "$s")/episodes.csv" ] ||
      fail "the records beside $s were not gzipped"
  done
  steps=$(tail -n 1 "$work/out/$name/metrics.jsonl" | sed -n 's/.*"env_steps": *"\{0,1\}\([0-9]*\).*/\1/p')
  [ "$steps" -ge 128 ] || fail "$name trained $steps env steps, not 128"
  [ -f "$work/out/$name/config.pbtxt" ] && [ -f "$work/out/$name/TRAINING.md" ] || fail "$name lacks its config or TRAINING.md"
  [ -f "$work/out/$name/weights.pb" ] || fail "$name's small weights were not kept"
done
grep -q "nopenalty-128-argmax" "$work/out/compare-argmax/compare.md" || fail "compare-argmax does not list the second preset"
grep -q "base-128-sampled" "$work/out/compare-sampled/compare.md" || fail "compare-sampled does not list the first preset"

# 2. Run again: nothing to do.
campaign --out "$work/out" --budget 128 "$work/base.pbtxt" "$work/nopenalty.pbtxt" > "$work/again.log" 2>&1 ||
  { cat "$work/again.log"; fail "the second run failed"; }
[ "$(grep -c 'is done' "$work/again.log")" -eq 2 ] || { cat "$work/again.log"; fail "the second run redid work"; }

# 2b. Two training seeds per preset: one run each in <preset>/seed-S/ (qs-train --seed S), and
#     their evaluations pooled into the preset's row, which the comparison reads.
campaign --out "$work/seeds" --budget 128 --seeds 1,2 --set ppo.normalize_reward=true "$work/base.pbtxt" "$work/nopenalty.pbtxt" > "$work/seeds.log" 2>&1 ||
  { cat "$work/seeds.log"; fail "the campaign with --seeds did not finish"; }
for name in base nopenalty; do
  for s in 1 2; do
    grep -q "init_seed: $s\b" "$work/seeds/$name/seed-$s/config.pbtxt" || fail "$name/seed-$s was not trained with --seed $s"
    grep -q "normalize_reward: true" "$work/seeds/$name/seed-$s/config.pbtxt" || fail "$name/seed-$s was not trained with --set"
    grep -q "fresh, --set ppo.normalize_reward=true, --seed $s" "$work/seeds/$name/seed-$s/TRAINING.md" ||
      fail "$name/seed-$s/TRAINING.md does not say how it started"
    [ -f "$work/seeds/$name/seed-$s/eval/$name-s$s-128-sampled-single-room/summary.json" ] || fail "no evaluation of $name seed $s"
  done
  for mode in argmax sampled; do
    pooled="$work/seeds/$name/eval/$name-128-$mode-single-room/summary.json"
    [ -f "$pooled" ] || { cat "$work/seeds.log"; fail "no pooled $pooled"; }
    grep -q '"episodes": 6' "$pooled" && grep -q "\"pooled_from\": \[\"$name-s1-128-$mode\", \"$name-s2-128-$mode\"\]" "$pooled" ||
      { cat "$pooled"; fail "$pooled is not the two seeds' 3 episodes each"; }
    [ -f "$(dirname "$pooled")/episodes.csv.gz" ] && [ ! -e "$(dirname "$pooled")/episodes.csv" ] ||
      fail "the pooled records beside $pooled were not gzipped"
  done
done
cmp -s "$work/seeds/base/seed-1/weights.pb" "$work/seeds/base/seed-2/weights.pb" && fail "the two seeds trained the same weights"
grep -q "nopenalty-128-sampled" "$work/seeds/compare-sampled/compare.md" || fail "the comparison does not read the pooled rows"
campaign --out "$work/seeds" --budget 128 --seeds 1,2 "$work/base.pbtxt" "$work/nopenalty.pbtxt" > "$work/seeds-again.log" 2>&1 ||
  { cat "$work/seeds-again.log"; fail "the second run with --seeds failed"; }
[ "$(grep -c 'is done' "$work/seeds-again.log")" -eq 4 ] || { cat "$work/seeds-again.log"; fail "the second run with --seeds redid work"; }
# A third seed for one preset joins its row.
campaign --out "$work/seeds" --budget 128 --seeds 3 "$work/base.pbtxt" > "$work/seed3.log" 2>&1 ||
  { cat "$work/seed3.log"; fail "the campaign for a third seed failed"; }
grep -q '"episodes": 9' "$work/seeds/base/eval/base-128-sampled-single-room/summary.json" &&
  grep -q '"pooled_from": \["base-s1-128-sampled", "base-s2-128-sampled", "base-s3-128-sampled"\]' \
    "$work/seeds/base/eval/base-128-sampled-single-room/summary.json" || fail "the third seed did not join the row"

# 3. Stopped mid-training: the state lands in the results folder; from there (run folders gone)
#    the campaign goes on by warm start and finishes at the budget.
# Started directly, not through the function, so that $! is the campaign's own pid.
bash "$src/deploy/workflows/campaign.sh" --bin "$bin" --runs-dir "$work/runs" --actors 1 --episodes 3 \
  --out "$work/long" --budget 3200 --keep-weights-mb 0 "$work/base.pbtxt" > "$work/long.log" 2>&1 &
pid=$!
metrics="$work/runs/campaign-long-base/metrics.jsonl"
for _ in $(seq 1 600); do
  [ -f "$metrics" ] && [ "$(wc -l < "$metrics")" -ge 3 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.2
done
[ -f "$metrics" ] && [ "$(wc -l < "$metrics")" -ge 3 ] || { cat "$work/long.log"; fail "training did not start"; }
kill -TERM "$pid"  # SIGINT: ignored by a background job of a script
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 130 ] || { cat "$work/long.log"; fail "a stopped campaign exits 130, not $rc"; }
[ -f "$work/long/base/weights.pb" ] || fail "the stopped preset's weights were not saved"
saved=$(tail -n 1 "$work/long/base/metrics.jsonl" | sed -n 's/.*"env_steps": *"\{0,1\}\([0-9]*\).*/\1/p')
[ "$saved" -ge 192 ] && [ "$saved" -lt 3200 ] || fail "saved state at $saved env steps"
rm -rf "$work/runs"
campaign --out "$work/long" --budget 3200 --keep-weights-mb 0 "$work/base.pbtxt" > "$work/resume.log" 2>&1 ||
  { cat "$work/resume.log"; fail "the continued campaign failed"; }
grep -q "warm start from $work/long/base at $saved env steps" "$work/resume.log" || { cat "$work/resume.log"; fail "no warm start"; }
grep -q "warm start from the saved state at $saved" "$work/long/base/TRAINING.md" || fail "TRAINING.md does not record the warm start"
# One learning curve, env steps strictly increasing across the two pieces, ending at the budget.
sed -n 's/.*"env_steps": *"\{0,1\}\([0-9]*\).*/\1/p' "$work/long/base/metrics.jsonl" |
  awk 'NR > 1 && $1 <= prev { bad = 1 } { prev = $1 } END { exit bad || prev < 3200 }' ||
  fail "metrics.jsonl is not one increasing curve to 3200 steps"
[ -f "$work/long/base/eval/base-3200-argmax-single-room/summary.json" ] || fail "no evaluation after the warm start"
[ ! -f "$work/long/base/weights.pb" ] || fail "weights over --keep-weights-mb were kept"

# 4. Bad input: a clear error and nothing started.
if campaign --out "$work/bad" "$work/missing.pbtxt" > "$work/bad.log" 2>&1; then fail "a missing preset was accepted"; fi
grep -q "preset $work/missing.pbtxt does not exist" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
if campaign --out "$work/bad" --budget 12x "$work/base.pbtxt" > "$work/bad.log" 2>&1; then fail "a bad budget was accepted"; fi
grep -q "budget must be a positive integer" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear budget error"; }
if campaign --out "$work/bad" --seeds 1,x "$work/base.pbtxt" > "$work/bad.log" 2>&1; then fail "a bad seed was accepted"; fi
grep -q "seeds takes positive integers separated by commas, not 'x'" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear seeds error"; }
[ ! -e "$work/bad" ] || fail "a refused campaign made its results folder"

# 5. The committed study as the results folder: refused with one line naming it, nothing trained,
#    nothing in the folder written or changed.
committed="$src/models/ablations"
before=$(git -C "$src" status --porcelain --untracked-files=all -- models/ablations)
touch "$work/marker"
rc=0
campaign --out "$committed" --budget 128 "$work/base.pbtxt" > "$work/committed.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { cat "$work/committed.log"; fail "a campaign into $committed exits 1, not $rc"; }
[ "$(wc -l < "$work/committed.log")" -eq 1 ] &&
  grep -q "campaign: $committed holds files tracked by git.*choose a fresh folder, e.g. runs/ablations" "$work/committed.log" ||
  { cat "$work/committed.log"; fail "unclear refusal of the committed study"; }
[ "$(git -C "$src" status --porcelain --untracked-files=all -- models/ablations)" = "$before" ] ||
  { git -C "$src" status --porcelain -- models/ablations; fail "the refused campaign changed models/ablations"; }
[ -z "$(find "$committed" -newer "$work/marker" -print -quit)" ] || fail "the refused campaign wrote into $committed"
[ ! -e "$work/runs/campaign-ablations-base" ] || fail "the refused campaign started training"
echo "campaign test passed"
