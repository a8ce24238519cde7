#!/usr/bin/env bash
# Learning curves of a run: mean episode return, success rate and H_mu at episode end against
# env steps, from runs/<run>/metrics.jsonl (qs-learner and qs-train --in-process write the same
# format, learner/service/metrics_log.h), drawn with gnuplot; optionally beside qs-eval baselines (their summary.json files).
#   deploy/plot-training.sh RUN_DIR OUT.png [BASELINE_DIR...]
set -euo pipefail
run=${1:?usage: plot-training.sh RUN_DIR OUT.png [BASELINE_DIR...]}
out=${2:?usage: plot-training.sh RUN_DIR OUT.png [BASELINE_DIR...]}
shift 2
log="$run/metrics.jsonl"
[[ -f "$log" ]] || { echo "plot-training.sh: no metrics.jsonl in $run" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "plot-training.sh: gnuplot is not installed (deploy/setup.sh installs it)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The first "key": number of a line (later sections, e.g. "recording", reuse some keys).
field() { grep -o "\"$1\": [-0-9.e+]*" | head -n 1 | sed 's/.*: //'; }
# One row per update that saw episodes: env_steps return success final_entropy.
while IFS= read -r line; do
  eps=$(field episodes <<<"$line")
  [[ -n "$eps" && "$eps" != 0 ]] || continue
  printf '%s %s %s %s\n' "$(field env_steps <<<"$line")" "$(field mean_return <<<"$line")" \
    "$(field success_rate <<<"$line")" "$(field mean_final_entropy <<<"$line")"
done <"$log" >"$tmp/curve.dat"
[[ -s "$tmp/curve.dat" ]] || { echo "plot-training.sh: no update with finished episodes in $log" >&2; exit 1; }
baselines=""
for b in "$@"; do
  name=$(basename "$b")
  h=$(tr -d '\n ' <"$b/summary.json" | sed -n 's/.*"residual_entropy":{"mean":\([-0-9.e+]*\).*/\1/p')
  s=$(tr -d '\n ' <"$b/summary.json" | sed -n 's/.*"success_rate_end":\([-0-9.e+]*\).*/\1/p')
  baselines+="$name $s $h"$'\n'
done
printf '%s' "$baselines" >"$tmp/baselines.dat"
gnuplot <<GP
set terminal pngcairo size 1500,450 font ",10" noenhanced
set output "$out"
set multiplot layout 1,3 title "$(basename "$run"): learning curves (one point per PPO update)"
set xlabel "env steps"
set grid
set key bottom right
set title "mean episode return"
plot "$tmp/curve.dat" using 1:2 with linespoints pt 7 ps 0.5 title "policy"
set title "success rate (H_mu < 0.05)"
set yrange [0:1.05]
plot "$tmp/curve.dat" using 1:3 with linespoints pt 7 ps 0.5 title "policy", \
     $(i=0; for b in "$@"; do s=$(sed -n "$((i+1))p" "$tmp/baselines.dat" | cut -d' ' -f2); printf '%s with lines dt 2 title "%s (qs-eval, 512 steps)", ' "$s" "$(basename "$b")"; i=$((i+1)); done) 1/0 notitle
set title "H_mu at episode end"
set yrange [0:1]
plot "$tmp/curve.dat" using 1:4 with linespoints pt 7 ps 0.5 title "policy", \
     $(i=0; for b in "$@"; do h=$(sed -n "$((i+1))p" "$tmp/baselines.dat" | cut -d' ' -f3); printf '%s with lines dt 2 title "%s (qs-eval, 512 steps)", ' "$h" "$(basename "$b")"; i=$((i+1)); done) 1/0 notitle
unset multiplot
GP
echo "wrote $out"
