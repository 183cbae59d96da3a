#!/usr/bin/env bash
# `make run`: the main job on its documented default (README, "make run").
# 1. M3PO trains on the cheap point-mass environment (hidden goal direction that
#    switches within an episode) with the bound-guided k schedule; the trainer
#    prints a status line per epoch, and the estimates and chosen k of every
#    epoch are printed as a table afterwards.
# 2. Pictures: the learning curve and estimator traces of that run, and the
#    paper's Figure 5 discrepancy contours for Theorems 2 and 3.
set -euo pipefail
m3po="$1"
out="$2"
run="$out/m3po-point-mass"
mkdir -p "$out"
rm -rf "$run"

# k: the depth-aware discrepancy (Theorem 5 with the measured j-step model errors E_1..E_10 in place
# of j eps_m', docs/theory.md); Theorem 3's own argmin is always 1 or kmax. Real-data ratio 0.5: at
# MBPO's 0.05 M3PO is unstable on point-mass at this budget (docs/results.md).
echo "== 1. M3PO on point-mass, k chosen each epoch by the depth-aware bound (tight form) from live estimates =="
"$m3po" train --env point-mass --algo m3po --seed 0 --epochs 6 --k-schedule "bound:theorem=depth,form=tight,kmax=10" \
  --real-ratio 0.5 \
  --random-steps 500 --eval-episodes 20 --policy-updates-per-step 10 --policy-hidden 64,64 --batch-size 128 \
  --encoder-hidden 16 --rollouts-per-step 20 --model-hidden 64,64 --ensemble-size 5 --elites 3 \
  --model-max-epochs 20 --out "$run"

echo
echo "== per-epoch estimates and the k the bound chose (from $run/progress.csv) =="
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; 
                   printf "%8s %5s %10s %8s %8s %8s %8s %4s  %s\n", "samples", "epoch", "return", "eps_m", "eps_pi", "eps_m_p", "slope", "k", "E_1;E_2;...;E_10 (j-step error)"; next }
         { printf "%8s %5s %10.2f %8.4f %8.4f %8.4f %8.4f %4s  %s\n", $col["samples"], $col["epoch"], $col["return_mean"],
                  $col["eps_m"], $col["eps_pi"], $col["eps_m_prime"], $col["slope"], $col["k"], $col["eps_m_prime_by_depth"] }' "$run/progress.csv"

echo
echo "== 2. pictures =="
for metric in return eps_m eps_pi k; do
  "$m3po" plot curves --runs "$run" --metric "$metric" --out "$out/$metric.png"
done
"$m3po" plot contour --theorem 2 --panel --out "$out/fig5a-theorem2.png"
"$m3po" plot contour --theorem 3 --panel --out "$out/fig5b-theorem3.png"
echo
echo "pictures (each with its data as .csv and gnuplot script as .gp beside it):"
ls -1 "$out"/*.png
