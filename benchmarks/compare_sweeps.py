#!/usr/bin/python3
"""Two runs of the same sweep side by side (e.g. before and after a change): per group of runs,
successes and the median best cost of each, the ratio of the medians, the ratio of the geometric
means and a two-sided permutation test of the mean log best cost (p; 20000 relabellings, seeded):
whether a change of the medians is more than the seeds' spread.

    /usr/bin/python3 benchmarks/compare_sweeps.py SWEEP_DIR_BEFORE SWEEP_DIR_AFTER

A group is the runs with the same config apart from the seed (as `mops report` groups them): the
sweep's group values, read from each run's overrides.yaml, minus `seed`.
"""
import json
import math
import os
import random
import statistics
import sys

import yaml


def groups(sweep):
    runs = []
    for name in sorted(os.listdir(sweep)):
        run = os.path.join(sweep, name)
        result = os.path.join(run, "result.json")
        if not name.startswith("run_") or not os.path.isfile(result):
            continue
        with open(os.path.join(run, "overrides.yaml")) as f:
            overrides = yaml.safe_load(f) or []  # ["key=value", ...]
        with open(result) as f:
            runs.append((overrides, json.load(f)))
    # the overrides every run shares (the sweep's own) name no group
    common = set.intersection(*(set(o) for o, _ in runs)) if runs else set()
    out = {}
    for overrides, r in runs:
        key = ",".join(o for o in overrides if o not in common and
                       o.split("=")[0] not in ("seed", "run.workers", "llm.options.transcript"))
        cost = r["best_cost"] if r["best_cost"] is not None else float("inf")
        out.setdefault(key, []).append((r["success"], cost, r.get("wall_s", 0.0)))
    return out


def log_costs(runs):
    return [math.log(max(c, 1e-300)) for _, c, _ in runs if math.isfinite(c)]


def permutation_p(x, y, relabellings=20000):
    """Two-sided p of the difference of the means of x and y (NaN unless both have 2+ values)."""
    if len(x) < 2 or len(y) < 2:
        return float("nan")
    observed = abs(statistics.mean(x) - statistics.mean(y))
    pooled, k, rng, hits = x + y, len(x), random.Random(1), 0
    for _ in range(relabellings):
        rng.shuffle(pooled)
        if abs(statistics.mean(pooled[:k]) - statistics.mean(pooled[k:])) >= observed - 1e-12:
            hits += 1
    return hits / relabellings


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = groups(sys.argv[1]), groups(sys.argv[2])
    print(f"{'group':<62} {'success':>9} {'median best cost':>24} {'ratio':>7} {'geo':>7} {'p':>5} {'wall s':>15}")
    for key in sorted(set(a) | set(b)):
        ra, rb = a.get(key, []), b.get(key, [])
        sa, sb = sum(s for s, _, _ in ra), sum(s for s, _, _ in rb)
        ma = statistics.median(c for _, c, _ in ra) if ra else float("nan")
        mb = statistics.median(c for _, c, _ in rb) if rb else float("nan")
        wa = sum(w for _, _, w in ra)
        wb = sum(w for _, _, w in rb)
        ratio = mb / ma if ma else float("nan")
        la, lb = log_costs(ra), log_costs(rb)
        geo = math.exp(statistics.mean(lb) - statistics.mean(la)) if la and lb else float("nan")
        p = permutation_p(la, lb)
        print(f"{key[:62]:<62} {sa:>2}/{len(ra):<2}{sb:>3}/{len(rb):<2} {ma:>11.4g} {mb:>11.4g} {ratio:>7.3f} "
              f"{geo:>7.3f} {p:>5.2f} {wa:>7.0f} {wb:>7.0f}")


if __name__ == "__main__":
    main()
