#!/usr/bin/env bash
# deploy/workflows/ship-policy.sh on a real policy folder (a tiny in-process training and its evaluation):
# it refuses fp32 weights; with fp16 ones (qs-export weights --fp16) it gzips the episode records,
# which qs-eval compare still reads, drops the SVGs, and reports the size; a folder over 16 MB is
# refused with its largest file named; a missing or foreign weights file is named.
#   ship_policy_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ship() { bash "$src/deploy/workflows/ship-policy.sh" --bin "$bin" "$@"; }

cat > "$work/tiny.pbtxt" <<'CFG'
run_id: "tiny"
scenario { preset: "single-room" }
env { max_steps: 20 }
network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 action_features: 8 lstm_hidden: 16 head_hidden: 8 }
ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 }
storage { record_rollouts: false }
CFG
"$bin/qs-train" --config "$work/tiny.pbtxt" --in-process --env-steps 64 --runs-dir "$work/runs" > "$work/train.log" 2>&1 ||
  { cat "$work/train.log"; fail "the tiny training failed"; }
m="$work/models/tiny"
mkdir -p "$m"
cp "$work/runs/tiny/checkpoints/weights.pb" "$work/runs/tiny/config.pbtxt" "$work/runs/tiny/metrics.jsonl" "$m/"
evaluate() {
  "$bin/qs-eval" --policy "$m" --episodes 3 --media 1 --threads 2 --name "$1" --out "$m/eval" > /dev/null
}

# fp32 weights: refused, nothing touched.
evaluate rl-argmax
if ship "$m" > "$work/out.log" 2>&1; then fail "fp32 weights were shipped"; fi
grep -q "$m/weights.pb holds fp32 parameters; run qs-export weights $m/weights.pb OUT --fp16" "$work/out.log" || { cat "$work/out.log"; fail "unclear fp32 error"; }
[ -f "$m/eval/rl-argmax-single-room/episodes.csv" ] || fail "a refused folder was changed"

# fp16 weights, evaluated again: shipped.
"$bin/qs-export" weights "$m/weights.pb" "$m/weights16.pb" --fp16 > /dev/null && mv "$m/weights16.pb" "$m/weights.pb"
rm -rf "$m/eval"
evaluate rl-argmax
evaluate rl-sampled-copy
ls "$m"/eval/rl-argmax-single-room/*.svg > /dev/null 2>&1 || fail "qs-eval wrote no SVG to remove (gnuplot missing?)"
ship "$m" > "$work/out.log" 2>&1 || { cat "$work/out.log"; fail "a small fp16 folder was refused"; }
grep -q "^ship-policy: $m is [0-9]* bytes (limit 16000000)$" "$work/out.log" || { cat "$work/out.log"; fail "no size report"; }
for e in rl-argmax rl-sampled-copy; do
  [ ! -e "$m/eval/$e-single-room/episodes.csv" ] && [ -f "$m/eval/$e-single-room/episodes.csv.gz" ] || fail "$e's records were not gzipped"
  [ -z "$(ls "$m/eval/$e-single-room/" | grep '\.svg$')" ] || fail "$e's SVGs stayed"
  [ -f "$m/eval/$e-single-room/curves_entropy.png" ] && [ -f "$m/eval/$e-single-room/curves.gp" ] || fail "$e lost its PNG or gnuplot script"
done
"$bin/qs-eval" compare "$m/eval/rl-argmax-single-room" "$m/eval/rl-sampled-copy-single-room" --out "$work/cmp" --no-plots > /dev/null ||
  fail "qs-eval compare does not read the gzipped records"
grep -q "^single-room,rl-argmax,rl-sampled-copy," "$work/cmp/tests.csv" || fail "compare of the gzipped records gave no test row"
ship "$m" > /dev/null 2>&1 || fail "shipping a shipped folder again failed"

# Over the limit: refused, the largest file named.
head -c 17000000 /dev/zero > "$m/eval/bulk.bin"
if ship "$m" > "$work/out.log" 2>&1; then fail "a folder over 16 MB was shipped"; fi
grep -q "over the 16000000-byte limit" "$work/out.log" && grep -q "^17000000 $m/eval/bulk.bin$" "$work/out.log" ||
  { cat "$work/out.log"; fail "the oversize error does not name the bulk"; }
rm "$m/eval/bulk.bin"

# Bad input.
echo "not weights" > "$m/weights.pb"
if ship "$m" > "$work/out.log" 2>&1; then fail "a foreign weights file was accepted"; fi
grep -q "$m/weights.pb is not a PolicyWeights file" "$work/out.log" || { cat "$work/out.log"; fail "unclear foreign-file error"; }
if ship "$work/none" > "$work/out.log" 2>&1; then fail "a missing folder was accepted"; fi
grep -q "$work/none/weights.pb does not exist" "$work/out.log" || { cat "$work/out.log"; fail "unclear missing-folder error"; }
echo "ship policy test passed"
