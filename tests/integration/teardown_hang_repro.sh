#!/usr/bin/env bash
# Reproducer of the Cyclone DDS teardown hang (docs/reliability.md, "A Cyclone DDS teardown hang"):
# a learner and two actors of a tiny run on loopback; once two updates are done, actor 0 is killed
# with SIGKILL; DELAY seconds later the learner gets SIGTERM, saves its state and tears DDS down.
# A learner still alive HANG_S seconds after its "stopped after N updates" line is hung in the teardown (its own bound,
# ExitAfter, ends it at 5 s): its threads' stacks are written to OUT/round-N/gdb.txt.
#   bash tests/integration/teardown_hang_repro.sh BIN_DIR [ROUNDS (20)] [DELAYS ("0 2 9 10 11")] [OUT]
# Each round uses the next DELAY of the list, cyclically; 10 s is Cyclone's default lease, when the
# killed actor's proxy participant is removed. Prints one line per round and the hang count. Not
# part of CTest: it is a probe of a race, not a pass/fail check.
set -uo pipefail
bin="${1:?usage: teardown_hang_repro.sh BIN_DIR [ROUNDS] [DELAYS] [OUT]}"
rounds="${2:-20}"
read -r -a delays <<<"${3:-0 2 9 10 11}"
out="${4:-$(mktemp -d /tmp/qs-teardown.XXXXXX)}"
hang_s=2.5
hangs=0

wait_for() {  # wait_for SECONDS COMMAND...: true once COMMAND succeeds, false after SECONDS
  local deadline=$((SECONDS + $1)); shift
  while ((SECONDS < deadline)); do "$@" && return 0; sleep 0.05; done
  return 1
}
updates() { [[ -f "$1" ]] && (($(wc -l <"$1") >= 2)); }
saved() { grep -q "stopped after .* updates" "$1" 2>/dev/null; }  # the learner's last line before the teardown

for ((r = 1; r <= rounds; r++)); do
  d="$out/round-$r"
  mkdir -p "$d"
  delay="${delays[$(((r - 1) % ${#delays[@]}))]}"
  domain=$((180 + r % 40))
  run="hang-$r"
  cat >"$d/tiny.pbtxt" <<EOF
run_id: "$run"
scenario { preset: "multi-room" }
env { max_steps: 20 }
network { conv1_channels: 4 conv2_channels: 4 conv3_channels: 4 encoder_features: 16 action_features: 8 lstm_hidden: 16 head_hidden: 8 }
ppo { n_envs: 2 n_steps: 32 seq_len: 16 minibatch_size: 32 total_steps: 6400000 }
transport { domain_id: $domain heartbeat_period_s: 0.2 }
storage { record_rollouts: false }
EOF
  "$bin/qs-learner" --config "$d/tiny.pbtxt" --runs-dir "$d/runs" --log-level debug >"$d/learner.log" 2>&1 &
  learner=$!
  "$bin/qs-actor" --run "$run" --actor-id 0 --envs 1 --domain "$domain" >"$d/actor0.log" 2>&1 &
  a0=$!
  "$bin/qs-actor" --run "$run" --actor-id 1 --envs 1 --domain "$domain" >"$d/actor1.log" 2>&1 &
  a1=$!
  if ! wait_for 60 updates "$d/runs/$run/metrics.jsonl"; then
    echo "round $r: no two updates in 60 s (see $d)"; kill -9 $learner $a0 $a1 2>/dev/null; continue
  fi
  kill -9 $a0
  sleep "$delay"
  kill -TERM $learner
  t0=$SECONDS
  wait_for 30 saved "$d/learner.log" || true
  sleep "$hang_s"
  verdict=clean
  if kill -0 $learner 2>/dev/null; then
    verdict=HUNG
    hangs=$((hangs + 1))
    gdb -p $learner -batch -ex "thread apply all bt" >"$d/gdb.txt" 2>&1
  fi
  wait $learner 2>/dev/null
  status=$?
  grep -q "DDS teardown did not finish" "$d/learner.log" && verdict="$verdict (ExitAfter fired)"
  kill -TERM $a1 2>/dev/null; wait $a1 2>/dev/null
  echo "round $r: actor 0 killed, SIGTERM ${delay} s later: $verdict, exit $status after $((SECONDS - t0)) s"
done
echo "teardown hangs: $hangs of $rounds rounds (logs in $out)"
