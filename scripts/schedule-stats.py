#!/usr/bin/env python3
# scripts/schedule-stats.py [--lowest-from SAMPLES] PROGRESS.csv...: what a run's k schedule did,
# from its own progress.csv (columns k, k_reason, bound, vacuous; docs/logs.md). Per run, over the
# epochs whose k_reason is not `not-ready` (the schedule had every estimate): how many, each
# reason's count, the k used (mean and a count per value), the smallest discrepancy C the bound
# found (`bound`: its range) and how many epochs it was vacuous; with --lowest-from, the lowest
# return_mean from that sample count on. Prints the numbers of docs/results.md's Q2 sections.
# Standard library only.
import argparse
import collections
import csv
import math
import pathlib
import statistics
import sys

COLUMNS = ("samples", "return_mean", "k", "k_reason", "bound", "vacuous")


def number(text):
    return float(text) if text not in ("", "nan") else math.nan


def load(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                sys.exit(f"schedule-stats: {path}: no column {', '.join(missing)} (a progress.csv has them)")
            return list(reader)
    except OSError as e:
        sys.exit(f"schedule-stats: {path}: {e.strerror}")


def describe(path, lowest_from):
    rows = load(path)
    measured = [r for r in rows if r["k_reason"] != "not-ready"]
    name = pathlib.Path(path).parent.name or path
    print(f"{name}: {len(rows)} epochs, {len(measured)} of them not waiting for estimates")
    if not measured:
        return
    reasons = collections.Counter(r["k_reason"] for r in measured)
    print("  k_reason: " + ", ".join(f"{reason} {n}" for reason, n in sorted(reasons.items())))
    ks = [int(number(r["k"])) for r in measured]
    counts = sorted(collections.Counter(ks).items())
    print(f"  k: mean {statistics.mean(ks):.2f}, " + ", ".join(f"{k}: {n}" for k, n in counts))
    bounds = [b for b in (number(r["bound"]) for r in measured) if not math.isnan(b)]
    vacuous = sum(number(r["vacuous"]) == 1 for r in measured)
    if bounds:
        print(f"  C: {min(bounds):.4g}-{max(bounds):.4g} over {len(bounds)} epochs, vacuous in {vacuous}")
    if lowest_from is not None:
        late = [number(r["return_mean"]) for r in rows if number(r["samples"]) >= lowest_from]
        if late:
            print(f"  lowest return from {lowest_from:g} samples: {min(late):.1f}")


def main():
    parser = argparse.ArgumentParser(description="What each run's k schedule did, from its progress.csv.")
    parser.add_argument("--lowest-from", type=float, metavar="SAMPLES",
                        help="also print the lowest return_mean from this sample count on")
    parser.add_argument("progress", nargs="+", metavar="PROGRESS.csv")
    args = parser.parse_args()
    for path in args.progress:
        describe(path, args.lowest_from)


if __name__ == "__main__":
    main()
