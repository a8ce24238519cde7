#!/usr/bin/env bash
# qs-analysis compare-curves (deploy/analysis) on made-up curves whose answers are known: the
# windowed means, the training episode length (--lengths: env steps per episode that ended, with the
# steps of updates in which none ended counted and a continuation's first line, whose update size is
# unknown, left out), the last line of an update that a resumed run wrote twice, '-' for a curve
# without episode counts, the plot, and the error for an argument that is not NAME=CURVE.
#   compare_curves_test.sh SOURCE_DIR
set -euo pipefail
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# Updates of 8192 env steps. 1-10: 32 episodes of 512 steps end at every other update (none at
# odd ones); 11-20: 32 episodes of 256 steps per update, return 1; then updates 16-20 again, as a
# run resumed from update 15 writes them: 64 episodes of 128 steps, return 5. The lines are in
# metrics.jsonl's format (learner/service/metrics_log.h): 64-bit integers as strings, the episode
# stats nested under "episodes".
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
def line(u, episodes, ret):
    return json.dumps({"update": str(u), "env_steps": str(8192 * u),
                       "episodes": {"episodes": episodes, "mean_return": ret, "success_rate": 0.5,
                                    "mean_final_entropy": 0.1}}) + "\n"
run = [line(u, 0 if u % 2 else 32, 1.0) for u in range(1, 11)] + [line(u, 32, 1.0) for u in range(11, 21)]
run += [line(u, 64, 5.0) for u in range(16, 21)]
open(f"{work}/run.jsonl", "w").writelines(run)
open(f"{work}/continued.jsonl", "w").writelines(run[10:15])  # a warm start's curve, from update 11
with open(f"{work}/counts-less.csv", "w") as f:
    f.write("# a curve without episode counts\nupdate,env_steps,mean_return,success_rate,mean_final_entropy\n")
    f.writelines(f"{u},{8192 * u},2.0,0.25,0.2\n" for u in range(1, 21))
PY
cc() { python3 "$src/deploy/analysis/qs-analysis" compare-curves "$@"; }
cc --lengths --window 40000 --at 40960,106496,147456 run="$work/run.jsonl" continued="$work/continued.jsonl" \
  flat="$work/counts-less.csv" > "$work/table.md" || { cat "$work/table.md"; fail "compare-curves failed"; }
cat "$work/table.md"
grep -q "^| env steps | run: return / success / H_mu / episode length | continued: .* | flat: .* |$" "$work/table.md" ||
  fail "no header with the episode length"
grep -q "^| 0.04096 M | 1.0 / 0.50 / 0.100 / 512.0 | - | 2.0 / 0.25 / 0.200 / - |$" "$work/table.md" ||
  fail "updates without episodes lost their steps, or a curve without counts got a length"
grep -q "^| 0.106496 M | 1.0 / 0.50 / 0.100 / 256.0 | 1.0 / 0.50 / 0.100 / 256.0 | 2.0 / 0.25 / 0.200 / - |$" "$work/table.md" ||
  fail "a continuation's first line was counted as one update's steps"
grep -q "^| 0.147456 M | 5.0 / 0.50 / 0.100 / 128.0 | - | 2.0 / 0.25 / 0.200 / - |$" "$work/table.md" ||
  fail "the resumed run's lines did not replace the ones it wrote again"
# Without --lengths the cells are as before: return / success / H_mu.
cc --window 40000 --at 106496 run="$work/run.jsonl" | grep -q "^| 0.106496 M | 1.0 / 0.50 / 0.100 |$" ||
  fail "the table without --lengths changed"
cc --lengths --window 40000 --at 106496 --plot "$work/curves.png" run="$work/run.jsonl" > /dev/null 2>&1 ||
  fail "the plot with the episode-length panel failed (gnuplot is installed by deploy/setup.sh)"
[ "$(head -c 4 "$work/curves.png" | tail -c 3)" = PNG ] || fail "no PNG drawn"
if cc "$work/run.jsonl" > "$work/bad.log" 2>&1; then fail "a curve without a name was accepted"; fi
grep -q "is not NAME=CURVE" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
echo "compare-curves test passed"
