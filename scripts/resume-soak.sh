#!/usr/bin/env bash
# The resume soak (docs/reliability.md): a tiny M3PO run on point-mass is killed
# with SIGKILL at KILLS random moments and resumed after each, and its final
# progress.csv must equal an uninterrupted run's in every column but wall_time.
#   scripts/resume-soak.sh M3PO [KILLS=10] [SEED=1]
# Exit 0 when equal; 1 with the differing lines otherwise. Writes only in a
# temporary folder, removed at the end.
set -euo pipefail
m3po=$1
kills=${2:-10}
seed=${3:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Small but complete: random steps, model refits, rollouts, evaluations, 6 epochs.
flags=(--env point-mass --algo m3po --seed 5 --epochs 6 --steps-per-epoch 150 --random-steps 60
       --eval-every 150 --eval-episodes 2 --rollout-every 30 --model-train-every 75 --rollouts-per-step 2
       --policy-updates-per-step 1 --batch-size 16 --policy-hidden 16 --encoder-hidden 4 --latent-size 2
       --history-length 4 --model-hidden 16 --model-gru-hidden 3 --ensemble-size 2 --elites 1
       --model-batch-size 32 --model-max-epochs 3 --threads 1)

start=$(date +%s%N)
"$m3po" train "${flags[@]}" --out "$work/whole" > /dev/null
whole=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')

# Time from each (re)start to its kill: uniform in [0.02 s, 2 T / (KILLS + 1)] for an
# uninterrupted run of T seconds, from a seeded awk generator, so that the kills fall
# all over the run (before the first checkpoint, mid-epoch, while one is written).
mapfile -t delays < <(awk -v n="$kills" -v s="$seed" -v t="$whole" \
  'BEGIN { srand(s); for (i = 0; i < n; ++i) printf "%.3f\n", 0.02 + rand() * 2 * t / (n + 1) }')
"$m3po" train "${flags[@]}" --out "$work/killed" > /dev/null &
pid=$!
killed=0
for d in "${delays[@]}"; do
  sleep "$d"
  if kill -0 "$pid" 2> /dev/null; then
    kill -KILL "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
    killed=$((killed + 1))
  else
    wait "$pid" 2> /dev/null || true
  fi
  # Resume if there is a checkpoint to resume from, else start again (killed before epoch 0 ended).
  if [ -f "$work/killed/checkpoint.bin" ]; then
    "$m3po" train --resume "$work/killed" > /dev/null &
  else
    rm -rf "$work/killed"
    "$m3po" train "${flags[@]}" --out "$work/killed" > /dev/null &
  fi
  pid=$!
done
wait "$pid"
# Every process is done; a run that was already complete resumes to "done" without change.
"$m3po" train --resume "$work/killed" > /dev/null

strip() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time") w = i }
                   { out = ""; for (i = 1; i <= NF; i++) if (i != w) out = out $i ","; print out }' "$1"; }
if diff <(strip "$work/whole/progress.csv") <(strip "$work/killed/progress.csv"); then
  echo "resume-soak: $killed SIGKILLs, progress.csv equal to the uninterrupted run's ($(($(wc -l < "$work/whole/progress.csv") - 1)) rows)"
else
  echo "resume-soak: progress.csv differs after $killed SIGKILLs (lines above: < uninterrupted, > killed and resumed)"
  exit 1
fi
