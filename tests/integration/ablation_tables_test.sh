#!/usr/bin/env bash
# qs-analysis ablation-tables (deploy/analysis) on a small study made of real evaluations (6
# multi-room episodes): the greedy planner stands in for the full policy and for the local-map row
# (the same episodes), random for the depth row. The tables carry each row's summary beside the
# thesis's, the findings come out as their tests say (depth worst: yes; more steps and fewer invalid
# actions for an identical row: no), and a study without its full row or its comparison is refused
# by name. The failure table (qs-analysis failure-table) and the entropy milestones (qs-analysis
# entropy-milestones) are checked on the same evaluations.
#   ablation_tables_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1 bin=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
study="$work/study"
evaluate() {  # policy, row
  "$bin/qs-eval" --policy "$1" --scenario multi-room --episodes 6 --media 0 --no-plots --threads 2 \
    --name "$2-1M-sampled" --out "$study/$2/eval" > /dev/null
}
evaluate greedy full
evaluate random no-depth
mkdir -p "$study/no-local-map/eval"
cp -r "$study/full/eval/full-1M-sampled-multi-room" "$study/no-local-map/eval/no-local-map-1M-sampled-multi-room"
sed -i 's/"method": "full-1M-sampled"/"method": "no-local-map-1M-sampled"/' \
  "$study/no-local-map/eval/no-local-map-1M-sampled-multi-room/summary.json"
"$bin/qs-eval" compare "$study"/{full,no-local-map,no-depth}/eval/*-multi-room --out "$study/compare-sampled" \
  --no-plots > /dev/null

qsa() { python3 "$src/deploy/analysis/qs-analysis" "$@"; }
tables() { qsa ablation-tables --study "$study" --bin "$bin" "$@"; }
tables > "$work/out.log" 2>&1 || { cat "$work/out.log"; fail "ablation-tables failed"; }
readme="$study/README.md"
[ -f "$readme" ] || fail "no $readme"

# The full row: the greedy summary's numbers, the thesis's RL row beside them.
end=$(sed -n 's/.*"success_rate_end": *\([0-9.]*\).*/\1/p' "$study/full/eval/full-1M-sampled-multi-room/summary.json")
printf -v end2 "%.2f" "$end"
grep -q "^| full policy | sampled | [0-9.]* / $end2 | .* | 0.61 / 0.97 | 246.9 ± 48.8 | 0.0192 ± 0.0635 | 0.9 ± 9.4 |$" "$readme" ||
  { cat "$readme"; fail "the full row does not carry its success $end2 beside the thesis's"; }
grep -q "^| depth image removed | sampled | 0.00 / 0.00 | — |" "$readme" || fail "the random depth row is not there"
grep -q "^| both entropy maps removed | sampled | not trained yet |" "$readme" || fail "a missing row is not marked"
# Table 5.3: our tests from compare-sampled/tests.csv, the thesis's beside them.
grep -q "^| depth image removed | sampled | 0.0156 | n/a | .* | 2.98e-32, 1.20e-06, 1.17e-60, 5.48e-39 |$" "$readme" ||
  { cat "$readme"; fail "the depth row's tests are not Table 5.3's layout"; }
grep -q "^| sampled | the depth ablation is the worst on success and on residual entropy | yes | against no-local-map: success p = 0.0156" "$readme" ||
  { cat "$readme"; fail "the depth finding does not hold against a greedy row"; }
grep -q "^| sampled | every ablation needs more steps to success than the full policy | \*\*no\*\* |.*no-depth: p = n/a (no successes)" "$readme" ||
  { cat "$readme"; fail "an identical row and a row without successes do not fail the steps finding"; }
grep -q "^| sampled | the entropy-map ablations take fewer invalid actions than the full policy | \*\*no\*\* | no-local-map: 0.0 against 0.0, p = \*\*1\*\*" "$readme" ||
  { cat "$readme"; fail "an identical row passes the invalid-actions finding"; }
grep -q "Rows not trained yet: no-entropy-maps, no-action-vector, no-time-penalty, no-collision-penalty." "$readme" ||
  fail "the rows still to train are not listed"

# qs-analysis failure-table on the same evaluations: greedy's failures counted from its records, and
# random's from gzipped ones; every failed episode is in a category or in "none of these".
gzip -9 "$study/no-depth/eval/no-depth-1M-sampled-multi-room/episodes.csv"
qsa failure-table "multi-room | greedy=$study/full/eval/full-1M-sampled-multi-room" \
  "multi-room | random=$study/no-depth/eval/no-depth-1M-sampled-multi-room" > "$work/failures.md" ||
  { cat "$work/failures.md"; fail "failure-table failed"; }
greedy_failed=$(awk -F, 'NR > 1 && $2 == 0' "$study/full/eval/full-1M-sampled-multi-room/episodes.csv" | wc -l)
grep -q "^| multi-room | greedy | $greedy_failed of 6 |" "$work/failures.md" || { cat "$work/failures.md"; fail "greedy's failures miscounted"; }
random_unexplored=$(awk -F, 'NR > 1 && $6 != 0' "$study/no-depth/eval/no-depth-1M-sampled-multi-room/behaviour.csv" | wc -l)
grep -q "^| multi-room | random | 6 of 6 | [0-9]* | [0-9]* | $random_unexplored | [0-9]* |$" "$work/failures.md" ||
  { cat "$work/failures.md"; fail "random's failures miscounted from gzipped records"; }
if qsa failure-table "x=$work/none" > "$work/bad.log" 2>&1; then fail "a missing folder was accepted"; fi
grep -q "$work/none/episodes.csv does not exist" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear failure-table error"; }
if qsa failure-table > "$work/bad.log" 2>&1; then fail "failure-table ran without arguments"; fi
grep -q "^usage: qs-analysis failure-table .*LABEL=EVAL_DIR" "$work/bad.log" || { cat "$work/bad.log"; fail "no usage line"; }

# qs-analysis entropy-milestones: its H_mu < 0.05 column is the median of qs-eval's success_step (the
# episodes that succeeded), random reaches no threshold at all, and bad thresholds are refused.
greedy_dir="$study/full/eval/full-1M-sampled-multi-room"
successes=$(awk -F, 'NR > 1 && $2 == 1 { print $3 }' "$greedy_dir/episodes.csv" | sort -n)
n_success=$(wc -l <<<"$successes")
median=$(awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }' <<<"$successes")
qsa entropy-milestones "greedy=$greedy_dir" \
  "random=$study/no-depth/eval/no-depth-1M-sampled-multi-room" > "$work/milestones.md" ||
  { cat "$work/milestones.md"; fail "entropy-milestones failed"; }
grep -q "^| greedy | .* | $median ($n_success of 6) | [0-9.]* ($n_success of 6) |$" "$work/milestones.md" ||
  { cat "$work/milestones.md"; fail "the 0.05 milestone is not the median success step $median of $n_success"; }
grep -q "^| random | .* | — (0 of 6) | — (0 of 6) |$" "$work/milestones.md" ||
  { cat "$work/milestones.md"; fail "random reached the success level"; }
if qsa entropy-milestones --thresholds 0.1,1.5 "g=$greedy_dir" > "$work/bad.log" 2>&1; then
  fail "a threshold above 1 bit was accepted"
fi
grep -q "thresholds 0.1,1.5: give two or more distinct values between 0 and 1" "$work/bad.log" ||
  { cat "$work/bad.log"; fail "unclear threshold error"; }
if qsa entropy-milestones "g=$work/none" > "$work/bad.log" 2>&1; then fail "a missing folder was accepted"; fi
grep -q "^entropy-milestones: $work/none/episodes.csv does not exist$" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear missing-folder error"; }
[ "$(wc -l < "$work/bad.log")" = 1 ] || { cat "$work/bad.log"; fail "a table was begun before the error"; }

# Bad input: a row without its comparison, and a study without the full row.
sed -i '/no-depth-1M-sampled/d' "$study/compare-sampled/tests.csv"
if tables > "$work/bad.log" 2>&1; then fail "a row missing from tests.csv was accepted"; fi
grep -q "compare-sampled/tests.csv has no row for no-depth" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
rm -rf "$study/full"
if tables > "$work/bad.log" 2>&1; then fail "a study without the full row was accepted"; fi
grep -q "full/eval has no sampled multi-room evaluation" "$work/bad.log" || { cat "$work/bad.log"; fail "unclear error"; }
echo "ablation tables test passed"
