#!/usr/bin/env bash
# Recipe screening on multi-room: each line of queue.txt is "NAME SEED [--set k=v ...]"; the first
# line without a finished evaluation is trained (deploy/configs/multi-room.pbtxt, the decided
# recipe, with the precision each line sets; 40 updates = 327,680 env steps, 2 actors) and then evaluated on the validation worlds
# 60001-60200 (200 episodes, sampled), into $S/eval (runs/screen-mr). Waits while another training
# runs; resumes an interrupted run; skips a run whose record is committed here; re-reads the queue,
# so lines can be added while it runs.
#   docs/reference/recipe-screening-multi-room/screen.sh    (QS_BIN: the binaries, build/release/bin)
here=$(cd "$(dirname "$0")" && pwd)  # this folder: the queue and the committed records
cd "$here/../../.."
B=${QS_BIN:-build/release/bin}
S=${QS_SCREEN:-runs/screen-mr}
while true; do
  while pgrep -f 'bin/qs-train' > /dev/null; do sleep 30; done
  line=$(while read -r name seed rest; do
           [[ -z "$name" || "$name" == \#* ]] && continue
           [[ -f $S/eval/$name-s$seed-multi-room/summary.json || -f $here/$name-s$seed/summary.json ]] && continue
           echo "$name $seed $rest"; break
         done < "$here/queue.txt")
  [[ -z "$line" ]] && { echo "$(date +%T) queue empty"; exit 0; }
  read -r name seed rest <<<"$line"
  run=smr-$name-s$seed
  echo "$(date +%T) start $run ($rest)"
  t0=$(date +%s)
  if [[ -f runs/$run/checkpoints/weights.pb && -f runs/$run/done ]]; then :; else
    R=; [[ -d runs/$run/checkpoints ]] && ls runs/$run/checkpoints/ckpt-*.pb > /dev/null 2>&1 && R=--resume
    [[ -z "$R" ]] && rm -rf runs/$run
    $B/qs-train --config deploy/configs/multi-room.pbtxt --env-steps 327680 --actors 2 --run $run \
      --seed $seed --set storage.record_rollouts=false --log-level warn $R $rest > $S/$run.log 2>&1 \
      && touch runs/$run/done
    [[ -f runs/$run/done ]] || { echo "$(date +%T) $run did not finish"; exit 1; }
  fi
  t1=$(date +%s)
  echo "$(date +%T) trained $run in $((t1 - t0)) s" | tee -a $S/times.txt
  $B/qs-eval --policy runs/$run/checkpoints/weights.pb --config runs/$run/config.pbtxt \
    --scenario multi-room --episodes 200 --seed-base 60001 --threads 2 --media 0 --no-plots \
    --name $name-s$seed --out $S/eval >> $S/$run.log 2>&1
  echo "$(date +%T) evaluated $run in $(( $(date +%s) - t1 )) s" | tee -a $S/times.txt
done
