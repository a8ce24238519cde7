#!/usr/bin/env bash
# A campaign: each run preset trained to one step budget, then evaluated on the evaluation worlds
# in both modes (argmax and sampled), into one results folder; the ablation study (thesis §5.3)
# is one campaign. It resumes where it stopped:
#   * a preset whose evaluations are in the results folder is done and skipped;
#   * a preset whose run folder (runs/<run>/) has a checkpoint continues it (qs-train --resume);
#   * otherwise, a preset whose results folder holds the state saved when it was stopped
#     (weights.pb, config.pbtxt, metrics.jsonl) continues from it (qs-train --warm-start): this is
#     how a campaign goes on on a fresh machine from a results folder kept elsewhere;
#   * otherwise it starts fresh.
# A results folder that holds files tracked by git (a committed study such as models/ablations)
# is refused before anything starts: its rows are done, so the campaign would reproduce nothing,
# and it would write into the committed files. Give a fresh folder (runs/ablations); to go on
# from a committed folder's saved state, copy it to a fresh folder first.
# Stopping it (Ctrl-C, or SIGTERM: a campaign started with nohup or & ignores SIGINT) stops the
# training gracefully and saves that state first.
#
#   deploy/workflows/campaign.sh --out DIR [--budget N] [--seeds S,S,...] [--set KEY=VALUE]... [--episodes N]
#                      [--actors N] [--keep-weights-mb M] [--bin DIR] [--runs-dir DIR] PRESET.pbtxt...
#
# --set overrides a config field of every preset's fresh start (qs-train --set; a run that goes on
# keeps the config it has), as the 1 M ablation study is reproduced with Table 4.1's PPO.
# DIR/<preset>/ gets config.pbtxt, metrics.jsonl (the whole learning curve), TRAINING.md and
# eval/<preset>-<budget>-{argmax,sampled}-<scenario>/ (qs-eval's summary.json, episodes.csv.gz, ...).
# With --seeds, each preset is trained once per seed (qs-train --seed S), each run in
# DIR/<preset>/seed-S/ with those same files (its evaluations named <preset>-sS-<budget>-<mode>),
# and DIR/<preset>/eval/<preset>-<budget>-<mode>-<scenario>/ is the evaluations of every seed in
# DIR/<preset>/ at this budget pooled (qs-eval pool: every seed's episodes as one method), which
# the comparison reads; a campaign with more seeds for one preset (the full policy's three)
# adds them to its row;
# DIR/compare-{argmax,sampled}/ get qs-eval compare of every preset against the first one
# (compare.md: the tables and tests; the entropy and success curves of all in one figure each).
# weights.pb stays in DIR/<preset>/ after the evaluation only if at most --keep-weights-mb
# (default 16: the repository's limit per policy).
# docs/results.md ("The ablation study") shows the command for the thesis's ablations.
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }

out="" budget=1000000 episodes=200 actors=2 keep_mb=16 bin="build/release/bin" runs_dir="runs"
presets=() seeds=() sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --budget) budget="$2"; shift 2 ;;
    --episodes) episodes="$2"; shift 2 ;;
    --actors) actors="$2"; shift 2 ;;
    --keep-weights-mb) keep_mb="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --runs-dir) runs_dir="$2"; shift 2 ;;
    --seeds) IFS=, read -r -a seeds <<< "$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --help|-h) usage ;;
    -*) echo "campaign: unknown flag $1" >&2; usage 2 >&2 ;;
    *) presets+=("$1"); shift ;;
  esac
done
[ -n "$out" ] || { echo "campaign: --out DIR is required" >&2; exit 2; }
# The repository is two levels above this script; the check applies where it is a git checkout.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)
if command -v git >/dev/null 2>&1 && [ "$(git -C "$root" rev-parse --show-toplevel 2>/dev/null)" = "$root" ] &&
   git -C "$root" ls-files --error-unmatch -- "$(realpath -m -- "$out")" >/dev/null 2>&1; then
  echo "campaign: $out holds files tracked by git (a committed study); choose a fresh folder, e.g. runs/ablations" >&2
  exit 1
fi
[ ${#presets[@]} -gt 0 ] || { echo "campaign: no presets given" >&2; exit 2; }
[[ "$budget" =~ ^[1-9][0-9]*$ ]] || { echo "campaign: --budget must be a positive integer, not '$budget'" >&2; exit 2; }
[[ "$episodes" =~ ^[1-9][0-9]*$ ]] || { echo "campaign: --episodes must be a positive integer, not '$episodes'" >&2; exit 2; }
[[ "$keep_mb" =~ ^[0-9]+$ ]] || { echo "campaign: --keep-weights-mb must be a whole number, not '$keep_mb'" >&2; exit 2; }
[[ "$actors" =~ ^[1-9][0-9]*$ ]] || { echo "campaign: --actors must be a positive integer, not '$actors'" >&2; exit 2; }
for s in "${seeds[@]}"; do
  [[ "$s" =~ ^[1-9][0-9]*$ ]] || { echo "campaign: --seeds takes positive integers separated by commas, not '$s'" >&2; exit 2; }
done
for p in "${presets[@]}"; do
  [ -f "$p" ] || { echo "campaign: preset $p does not exist" >&2; exit 2; }
done
for b in qs-train qs-eval; do
  [ -x "$bin/$b" ] || { echo "campaign: cannot find $bin/$b (build it: cmake --build --preset release)" >&2; exit 2; }
done
mkdir -p "$out"

# 1000000 -> 1M, 500000 -> 500k: the budget's label in method names.
label() {
  local n=$1
  if (( n % 1000000 == 0 )); then echo "$((n / 1000000))M"
  elif (( n % 1000 == 0 )); then echo "$((n / 1000))k"
  else echo "$n"; fi
}
blabel=$(label "$budget")

# The env steps of the last line of a metrics.jsonl (0 if none; protobuf's JSON quotes 64-bit
# integers: "env_steps":"3200").
last_steps() {
  [ -s "$1" ] || { echo 0; return; }
  tail -n 1 "$1" | sed -n 's/.*"env_steps": *"\{0,1\}\([0-9]*\).*/\1/p' | { read -r v || true; echo "${v:-0}"; }
}

# The scenario preset of a run config file.
scenario_of() { sed -n 's/.*preset: *"\([a-z-]*\)".*/\1/p' "$1" | head -n 1; }

child=""
stopping=0
on_signal() {
  stopping=1
  # SIGTERM: a background child of a script ignores SIGINT, and qs-train stops gracefully on either.
  if [ -n "$child" ] && kill -0 "$child" 2>/dev/null; then kill -TERM "$child" 2>/dev/null || true; fi
}
trap on_signal INT TERM

# Runs a command in the background so that a signal reaches this script at once, and waits.
run_child() {
  "$@" &
  child=$!
  local rc=0
  while true; do
    wait "$child" && rc=0 || rc=$?
    kill -0 "$child" 2>/dev/null || break  # wait returned for a signal, not for the child's exit
  done
  child=""
  return "$rc"
}

# Copies a run folder's state into the results folder: config, the learning curve so far
# (appended to what is there from earlier pieces) and the newest weights.
save_state() {
  local run_dir=$1 dest=$2 prior=$3
  [ -f "$run_dir/checkpoints/weights.pb" ] || return 0
  cp "$run_dir/config.pbtxt" "$dest/config.pbtxt"
  if [ -s "$run_dir/metrics.jsonl" ]; then
    # Lines past what dest already has (a warm start continues the step axis).
    awk -v after="$prior" 'match($0, /"env_steps": *"?[0-9]+/) {
        v = substr($0, RSTART, RLENGTH); sub(/.*: *"?/, "", v); if (v + 0 > after + 0) print }' \
      "$run_dir/metrics.jsonl" >> "$dest/metrics.jsonl"
  fi
  cp "$run_dir/checkpoints/weights.pb" "$dest/weights.pb.tmp" && mv "$dest/weights.pb.tmp" "$dest/weights.pb"
}

# Trains one run of a preset to the budget and evaluates it in both modes, into dest:
#   train_and_evaluate PRESET DEST RUN METHOD [SEED]
# METHOD names the evaluations (eval/METHOD-<budget>-<mode>-<scenario>/); SEED, where given, is
# qs-train --seed for a fresh start (a resumed or warm-started run keeps the seeds it has).
train_and_evaluate() {
  local preset=$1 dest=$2 run=$3 method=$4 seed=${5:-}
  local scenario how prior rc steps mode summary flags bytes
  scenario=$(scenario_of "$preset")
  mkdir -p "$dest/eval"
  if [ -f "$dest/eval/$method-$blabel-argmax-$scenario/summary.json" ] &&
     [ -f "$dest/eval/$method-$blabel-sampled-$scenario/summary.json" ]; then
    echo "campaign: $method is done ($dest)"
    return 0
  fi

  prior=$(last_steps "$dest/metrics.jsonl")
  if (( prior < budget )); then
    if ls "$runs_dir/$run/checkpoints/"ckpt-*.pb >/dev/null 2>&1; then
      echo "campaign: $method: resuming $runs_dir/$run"
      how="resumed run folder $runs_dir/$run"
      args=(--run "$run" --resume)
    elif [ -f "$dest/weights.pb" ] && [ -f "$dest/config.pbtxt" ] && (( prior > 0 )); then
      run="$run-from-$prior"
      echo "campaign: $method: warm start from $dest at $prior env steps (run $run)"
      how="warm start from the saved state at $prior env steps"
      args=(--run "$run" --warm-start "$dest")
    else
      echo "campaign: $method: training from scratch (run $run)"
      how="fresh"
      args=(--config "$preset" --run "$run" "${sets[@]}")
      how="fresh${sets[*]:+, ${sets[*]}}"
      [ -z "$seed" ] || { args+=(--seed "$seed"); how="$how, --seed $seed"; }
      : > "$dest/metrics.jsonl"
      prior=0
    fi
    echo "| $(date -u +%Y-%m-%dT%H:%MZ) | $how | $prior |" >> "$dest/sessions.md"
    rc=0
    run_child "$bin/qs-train" "${args[@]}" --runs-dir "$runs_dir" --actors "$actors" --env-steps "$budget" || rc=$?
    save_state "$runs_dir/$run" "$dest" "$prior"
    if (( stopping )); then
      echo "campaign: stopped during $method; its state is in $dest (run the same command to go on)"
      exit 130
    fi
    (( rc == 0 )) || { echo "campaign: qs-train failed for $method (exit $rc); logs in $runs_dir/$run/logs" >&2; exit 1; }
  fi
  steps=$(last_steps "$dest/metrics.jsonl")
  (( steps >= budget )) || { echo "campaign: $method stopped at $steps of $budget env steps" >&2; exit 1; }

  for mode in argmax sampled; do
    summary="$dest/eval/$method-$blabel-$mode-$scenario/summary.json"
    [ -f "$summary" ] && continue
    flags=()
    [ "$mode" = argmax ] && flags=(--argmax)
    echo "campaign: $method: evaluating ($mode) on $episodes episodes of $scenario"
    rc=0
    run_child "$bin/qs-eval" --policy "$dest" --scenario "$scenario" --episodes "$episodes" \
      --name "$method-$blabel-$mode" --out "$dest/eval" "${flags[@]}" || rc=$?
    (( stopping )) && { echo "campaign: stopped while evaluating $method; run the same command to go on"; exit 130; }
    (( rc == 0 )) || { echo "campaign: qs-eval failed for $method ($mode, exit $rc)" >&2; exit 1; }
    # The first episode's picture stays; its video (1-7 MB) would make every row of a study
    # weigh down the repository. The records are gzipped (a quarter of the size; qs-eval compare
    # reads episodes.csv.gz as it is).
    rm -f "$dest/eval/$method-$blabel-$mode-$scenario/episode.mp4"
    gzip -9 -f "$dest/eval/$method-$blabel-$mode-$scenario/episodes.csv"
  done
  bytes=$(stat -c %s "$dest/weights.pb")
  if (( bytes > keep_mb * 1048576 )); then
    rm -f "$dest/weights.pb"
    echo "campaign: $method: weights ($((bytes / 1048576)) MB) not kept (over --keep-weights-mb $keep_mb)"
  fi
  {
    echo "# $method: $budget env steps, then $episodes evaluation episodes in each mode"
    echo
    echo "Preset \`$preset\`${seed:+ with \`--seed $seed\`}, trained and evaluated by \`deploy/workflows/campaign.sh\`; \`config.pbtxt\` has every field."
    echo
    echo "| started (UTC) | how | from env steps |"
    echo "|---|---|---|"
    cat "$dest/sessions.md"
  } > "$dest/TRAINING.md"
}

for preset in "${presets[@]}"; do
  name=$(basename "$preset" .pbtxt)
  scenario=$(scenario_of "$preset")
  [ -n "$scenario" ] || { echo "campaign: $preset names no scenario preset" >&2; exit 2; }
  if [ ${#seeds[@]} -eq 0 ]; then
    train_and_evaluate "$preset" "$out/$name" "campaign-$(basename "$out")-$name" "$name"
    continue
  fi
  # One run per training seed in DIR/<preset>/seed-S/, then their evaluations pooled into the
  # preset's row (DIR/<preset>/eval/), which the comparison and the tables read as one method.
  for s in "${seeds[@]}"; do
    train_and_evaluate "$preset" "$out/$name/seed-$s" "campaign-$(basename "$out")-$name-s$s" "$name-s$s" "$s"
  done
  # The row is every seed evaluated at this budget, those of an earlier campaign into the same
  # folder too (the full policy's third seed, say), in seed order.
  for mode in argmax sampled; do
    mapfile -t parts < <(ls -d "$out/$name/seed-"*/eval/"$name-s"*"-$blabel-$mode-$scenario" |
                         sed 's/.*\/seed-\([0-9]*\)\/eval\/.*/\1 &/' | sort -n | cut -d' ' -f2-)
    "$bin/qs-eval" pool "${parts[@]}" --name "$name-$blabel-$mode" --out "$out/$name/eval" > /dev/null
    gzip -9 -f "$out/$name/eval/$name-$blabel-$mode-$scenario/episodes.csv"  # as each seed's records
  done
done

# Every preset against the first (the reference row), per mode.
first=$(basename "${presets[0]}" .pbtxt)
for mode in argmax sampled; do
  dirs=()
  for preset in "${presets[@]}"; do
    name=$(basename "$preset" .pbtxt)
    dirs+=("$out/$name/eval/$name-$blabel-$mode-$(scenario_of "$preset")")
  done
  "$bin/qs-eval" compare "${dirs[@]}" --out "$out/compare-$mode" > /dev/null
done
echo "campaign: done; $out/compare-argmax/compare.md and $out/compare-sampled/compare.md hold the tables ($first first)"
