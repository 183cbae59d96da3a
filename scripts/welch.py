#!/usr/bin/env python3
# scripts/welch.py SUMMARY.csv --algo ALGO --k-schedule K [--column last|final]: each group of a
# `m3po sweep collect` summary.csv against one baseline group of the same env, by Welch's t-test
# on the seeds' values (the summary's mean, sample standard deviation and run count n): the
# difference of the means, its standard error sqrt(s_a^2/n_a + s_b^2/n_b), t, the
# Welch-Satterthwaite degrees of freedom and the two-sided p under Student's t. Prints the
# comparisons docs/results.md quotes. Standard library only.
import argparse
import csv
import math
import sys


def number(text):
    return float(text) if text not in ("", "nan") else math.nan


def incomplete_beta(a, b, x):
    """The regularized incomplete beta function I_x(a, b), by its continued fraction (modified
    Lentz), on the side of x where that converges fast."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    if x > (a + 1.0) / (a + b + 2.0):
        return 1.0 - incomplete_beta(b, a, 1.0 - x)
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)) / a
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    f = d
    for m in range(1, 500):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            f *= c * d
        if abs(c * d - 1.0) < 1e-15:
            break
    return front * f


def two_sided_p(t, df):
    """P(|T| >= |t|) for Student's t with df degrees of freedom (df > 0, not necessarily whole)."""
    return incomplete_beta(df / 2.0, 0.5, df / (df + t * t))


def welch(mean_a, sd_a, n_a, mean_b, sd_b, n_b):
    """(b - a, its standard error, t, degrees of freedom, two-sided p); nan where undefined."""
    va, vb = sd_a * sd_a / n_a, sd_b * sd_b / n_b
    diff = mean_b - mean_a
    se = math.sqrt(va + vb)
    if not se > 0.0:
        return diff, se, math.nan, math.nan, math.nan
    t = diff / se
    df = (va + vb) ** 2 / (va * va / (n_a - 1) + vb * vb / (n_b - 1))
    return diff, se, t, df, two_sided_p(t, df)


def load(path, column):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            fields = reader.fieldnames or []
            if column == "last":
                column = next((c[:-len("_mean")] for c in fields if c.startswith("last") and c.endswith("_mean")), "lastN")
            needed = ["env", "algo", "k_schedule", "n", f"{column}_mean", f"{column}_std"]
            missing = [c for c in needed if c not in fields]
            if missing:
                sys.exit(f"welch: {path}: no column {', '.join(missing)} (a `m3po sweep collect` summary.csv has them)")
            return column, [dict(row, mean=number(row[f"{column}_mean"]), sd=number(row[f"{column}_std"]),
                                 n=int(row["n"])) for row in reader]
    except OSError as e:
        sys.exit(f"welch: {path}: {e.strerror}")


def main():
    parser = argparse.ArgumentParser(
        description="Each group of a sweep's summary.csv against a baseline group, by Welch's t-test over seeds.")
    parser.add_argument("summary", metavar="SUMMARY.csv", help="written by `m3po sweep collect`")
    parser.add_argument("--algo", required=True, help="the baseline group's algo, e.g. m3po")
    parser.add_argument("--k-schedule", required=True, help="the baseline group's k_schedule, e.g. fixed:1 (none for pearl)")
    parser.add_argument("--column", default="last", choices=("last", "final"),
                        help="which per-run value: last (the summary's lastN, the default) or final")
    args = parser.parse_args()
    column, groups = load(args.summary, args.column)
    for env in dict.fromkeys(g["env"] for g in groups):  # In the summary's order.
        mine = [g for g in groups if g["env"] == env]
        base = next((g for g in mine if g["algo"] == args.algo and g["k_schedule"] == args.k_schedule), None)
        if base is None:
            sys.exit(f"welch: {args.summary}: no group algo {args.algo}, k_schedule {args.k_schedule} for env {env}")
        print(f"{env}: {column} against {args.algo} {args.k_schedule} "
              f"({base['mean']:.1f} +- {base['sd']:.1f}, n {base['n']})")
        for g in mine:
            if g is base:
                continue
            head = f"  {g['algo']} {g['k_schedule']}: {g['mean']:.1f} +- {g['sd']:.1f}, n {g['n']}"
            if base["n"] < 2 or g["n"] < 2:
                print(head + ": no test (a group of one run has no spread)")
                continue
            diff, se, t, df, p = welch(base["mean"], base["sd"], base["n"], g["mean"], g["sd"], g["n"])
            print(head + f"; difference {diff:+.1f}, standard error {se:.1f}, t {t:.2f}, df {df:.2f}, p {p:.3f}")


if __name__ == "__main__":
    main()
