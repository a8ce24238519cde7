#!/usr/bin/env bash
# The two examples of docs/metrics.md against a live tiny run with real processes (loopback DDS):
# the C subscriber (deploy/examples/metrics_subscriber.c) reads qs/metrics straight off DDS and
# its framed payloads decode with protoc as the run's TrainingMetrics; the Python one
# (deploy/examples/python/metrics_subscriber.py) reads qs-monitor --json and prints one line per
# update. Bad input to either is one line on stderr and exit 1.
#   metrics_subscribers_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
work=$(mktemp -d)
pid=
cleanup() {
  if [ -n "$pid" ]; then kill -TERM "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$bin/metrics_subscriber" ] || fail "$bin/metrics_subscriber is not built (target metrics_subscriber)"
command -v protoc > /dev/null || fail "protoc not found (Debian's protobuf-compiler, which the build needs too)"
c_sub=$bin/metrics_subscriber
py_sub=$src/deploy/examples/python/metrics_subscriber.py
# The C example is a plain Cyclone program: it takes qs-train's built-in 'local' profile from the
# file it is built from, as docs/metrics.md says.
export CYCLONEDDS_URI="file://$src/common/transport/profiles/cyclonedds-local.xml"

# one_line_error NAME CMD...: CMD exits 1 with exactly one line on stderr and nothing on stdout;
# prints that line.
one_line_error() {
  local name=$1 rc=0
  shift
  "$@" > "$work/$name.out" 2> "$work/$name.err" || rc=$?
  [ "$rc" -eq 1 ] || { cat "$work/$name.err" >&2; fail "$name: exit $rc, not 1"; }
  [ "$(wc -l < "$work/$name.err")" -eq 1 ] || { cat "$work/$name.err" >&2; fail "$name: not one line on stderr"; }
  [ ! -s "$work/$name.out" ] || fail "$name: wrote to stdout"
  cat "$work/$name.err"
}

# Bad input, before anything runs.
grep -q "^metrics_subscriber: --run: required" <<<"$(one_line_error no-run "$c_sub" --count 2)" || fail "no --run: unclear error"
grep -q "run id is 1..64 characters" <<<"$(one_line_error wildcard "$c_sub" --run 'tiny*' --count 2)" ||
  fail "a partition wildcard as run id: unclear error"
grep -q -- "--count '0'" <<<"$(one_line_error count0 "$c_sub" --run tiny --count 0)" || fail "--count 0: unclear error"
grep -q -- "--domain '231'" <<<"$(one_line_error domain "$c_sub" --run tiny --domain 231)" || fail "--domain 231: unclear error"
grep -q "unknown argument '--bogus'" <<<"$(one_line_error unknown "$c_sub" --run tiny --bogus)" || fail "unknown flag: unclear error"
grep -q -- "--run" <<<"$(one_line_error py-no-run python3 "$py_sub" --monitor "$bin/qs-monitor" --updates 2)" ||
  fail "python: no --run: unclear error"
"$c_sub" --help | grep -q "^usage: metrics_subscriber --run NAME" || fail "metrics_subscriber --help"

# The tiny preset and its own domain, as in eval_every_test.sh: updates every few tenths of a second.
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
# Started directly, not through a function, so that $! is qs-train itself (SIGTERM below).
"$bin/qs-train" --config "$work/tiny.pbtxt" --runs-dir "$work/runs" --actors 1 --env-steps 1000000 > "$work/train.log" 2>&1 &
pid=$!
# Training has begun once the learner wrote its first update.
for _ in $(seq 1200); do
  [ -s "$work/runs/tiny/metrics.jsonl" ] && break
  kill -0 "$pid" 2>/dev/null || { cat "$work/train.log" >&2; fail "qs-train exited before its first update"; }
  sleep 0.1
done
[ -s "$work/runs/tiny/metrics.jsonl" ] || { cat "$work/train.log" >&2; fail "no update within 120 s"; }

# C: two samples, each a 4-byte little-endian length and a TrainingMetrics of run "tiny".
"$c_sub" --run tiny --domain "$domain" --count 2 --timeout 90 > "$work/frames" 2> "$work/c.err" ||
  { cat "$work/c.err" >&2; fail "the C subscriber did not read 2 samples"; }
size=$(stat -c %s "$work/frames")
off=0 n=0 updates=()
while [ "$off" -lt "$size" ]; do
  [ $((off + 4)) -le "$size" ] || fail "frame $n: a length header cut short at byte $off of $size"
  read -r b0 b1 b2 b3 < <(od -An -tu1 -j "$off" -N4 "$work/frames")
  len=$(( b0 | (b1 << 8) | (b2 << 16) | (b3 << 24) ))
  [ $((off + 4 + len)) -le "$size" ] || fail "frame $n: $len bytes claimed, $((size - off - 4)) left"
  dd if="$work/frames" of="$work/frame$n.pb" iflag=skip_bytes,count_bytes skip=$((off + 4)) count="$len" status=none
  (cd "$src" && protoc --decode=qs.TrainingMetrics proto/metrics.proto) < "$work/frame$n.pb" > "$work/frame$n.txt" ||
    fail "frame $n ($len bytes) does not decode as qs.TrainingMetrics"
  grep -qx 'run_id: "tiny"' "$work/frame$n.txt" || { cat "$work/frame$n.txt" >&2; fail "frame $n: no run_id: \"tiny\""; }
  u=$(sed -n 's/^update: \([0-9][0-9]*\)$/\1/p' "$work/frame$n.txt")
  [ -n "$u" ] || { cat "$work/frame$n.txt" >&2; fail "frame $n: no update: field"; }
  updates+=("$u")
  off=$((off + 4 + len)) n=$((n + 1))
done
[ "$n" -eq 2 ] || fail "$n frames, not 2"
[ "${updates[1]}" -gt "${updates[0]}" ] || fail "C: updates ${updates[*]} do not increase"
echo "C subscriber: 2 frames ($size bytes), updates ${updates[*]}, decoded by protoc"

# Python: two lines, one per update, update numbers increasing.
python3 "$py_sub" --monitor "$bin/qs-monitor" --run tiny --domain "$domain" --updates 2 --timeout 90 > "$work/py.out" 2> "$work/py.err" ||
  { cat "$work/py.err" >&2; fail "the Python subscriber did not print 2 updates"; }
cat "$work/py.out"
[ "$(wc -l < "$work/py.out")" -eq 2 ] || fail "python: $(wc -l < "$work/py.out") lines, not 2"
number='-?[0-9]+(\.[0-9]+)?'
grep -Evq "^update [0-9]+  env_steps [0-9]+  success $number  return $number\$" "$work/py.out" && fail "python: a line not in the documented form"
mapfile -t py_updates < <(awk '{ print $2 }' "$work/py.out")
[ "${py_updates[1]}" -gt "${py_updates[0]}" ] || fail "python: updates ${py_updates[*]} do not increase"
# Its timeout: run 'other' of the same domain is another partition, so nothing arrives.
grep -q "0 of 1 updates of run 'other' within 3 s" \
  <<<"$(one_line_error py-timeout python3 "$py_sub" --monitor "$bin/qs-monitor" --run other --domain "$domain" --updates 1 --timeout 3)" ||
  fail "python: unclear timeout"
grep -q "0 of 1 samples on qs/metrics of run 'other'" \
  <<<"$(one_line_error c-timeout "$c_sub" --run other --domain "$domain" --count 1 --timeout 3)" ||
  fail "C: another run's partition was not kept apart, or an unclear timeout"

# Ctrl-C's SIGTERM: the learner saves and qs-train exits 0.
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
pid=
[ "$rc" -eq 0 ] || { cat "$work/train.log" >&2; fail "qs-train exited $rc after SIGTERM"; }
grep -q "qs-train: stopping" "$work/train.log" || { cat "$work/train.log" >&2; fail "qs-train did not stop on SIGTERM"; }
echo "ok"
