#!/usr/bin/env python3
# scripts/trace-stats.py PROGRESS.csv...: per estimate, over the measured epochs of the runs' own
# progress.csv: epochs, mean, median standard error, mean |epoch-to-epoch move|, move / SE
# (mean move over median SE), and the share of epochs inside (0.05, 0.95).
# Prints the rows of the tables in docs/estimators.md ("The default on a learning run"). Standard library only.
import csv, sys, statistics as st
for metric, se in [("eps_m", "eps_m_std_error"), ("eps_m_prime", "eps_m_prime_std_error"),
                   ("eps_pi", "eps_pi_std_error"), ("eps_pi_tv_mean", "eps_pi_tv_mean_std_error")]:
    vals, ses, moves = [], [], []
    for path in sys.argv[1:]:
        rows = [r for r in csv.DictReader(open(path)) if r[metric] != "nan"]
        v = [float(r[metric]) for r in rows]
        vals += v; ses += [float(r[se]) for r in rows if r[se] != "nan"]
        moves += [abs(b - a) for a, b in zip(v, v[1:])]
    inside = sum(0.05 < x < 0.95 for x in vals)
    mse = st.median(ses) if ses else float("nan")
    mm = st.mean(moves) if moves else float("nan")
    print(f"| {metric} | {len(vals)} | {st.mean(vals):.3f} | {min(vals):.3f}–{max(vals):.3f} | {mse:.2g} | {mm:.2g} | {mm / mse:.1f} | {inside}/{len(vals)} |")
