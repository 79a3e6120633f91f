#!/usr/bin/python3
"""mops' optimiser plugins side by side with Debian's python3-cmaes (CyberAgent `cmaes`).

Run with Debian's interpreter (python3-cmaes lives there), from the repository root:

    /usr/bin/python3 benchmarks/optimizer_peer.py [--seeds 5] [--mops build/bin/mops]

For sphere, ellipsoid and Rosenbrock at n = 10, 20, 40 from x0 = 3*1 with sigma0 = 1 it prints the
median evaluations to f < 1e-8 and the optimiser overhead per evaluation of both, and their ratio;
then the ordering CMA-ES < hill climbing < random search on the 10-D ellipsoid at a fixed budget.
It checks the targets of issue 3 and exits 1 if one is missed.
"""
import argparse
import json
import statistics
import subprocess
import sys
import time

import numpy as np
from cmaes import CMA

FUNCTIONS = {
    "sphere": lambda x: float(np.dot(x, x)),
    "ellipsoid": lambda x: float(np.sum(1e6 ** (np.arange(len(x)) / (len(x) - 1)) * x * x)),
    "rosenbrock": lambda x: float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)),
}


def peer(function, n, seed, target, budget):
    """Evaluations python3-cmaes needs to reach the target, and its overhead per evaluation (s)."""
    f = FUNCTIONS[function]
    opt = CMA(mean=np.full(n, 3.0), sigma=1.0, seed=seed)
    evaluations, overhead = 0, 0.0
    while evaluations < budget:
        solutions = []
        for _ in range(opt.population_size):
            t = time.perf_counter()
            x = opt.ask()
            overhead += time.perf_counter() - t
            value = f(x)
            evaluations += 1
            solutions.append((x, value))
            if value < target:
                return evaluations, overhead / evaluations
        t = time.perf_counter()
        opt.tell(solutions)
        overhead += time.perf_counter() - t
        if opt.should_stop():
            break
    return None, overhead / max(evaluations, 1)


def ours(mops, optimizer, function, n, seeds, target, extra=()):
    cmd = [mops, "--quiet", "bench", "optimizer", "--optimizer", optimizer, "--function", function,
           "--dim", str(n), "--seeds", str(seeds), "--target", repr(target), "--x0", "3", "--sigma0", "1",
           *extra]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--mops", default="build/bin/mops")
    ap.add_argument("--target", type=float, default=1e-8)
    args = ap.parse_args()

    rows, ratios, ok = [], [], True
    print(f"median evaluations to f < {args.target:g} over {args.seeds} seeds, x0 = 3*1, sigma0 = 1")
    print(f"{'function':<11}{'n':>4}{'mops cmaes':>12}{'python3-cmaes':>15}{'ratio':>8}"
          f"{'mops us/eval':>14}{'peer us/eval':>14}")
    for n in (10, 20, 40):
        for function in ("sphere", "ellipsoid", "rosenbrock"):
            mine = ours(args.mops, "cmaes", function, n, args.seeds, args.target)
            peer_runs = [peer(function, n, seed, args.target, 1_000_000) for seed in range(1, args.seeds + 1)]
            peer_evals = [e for e, _ in peer_runs if e is not None]
            peer_median = statistics.median(peer_evals) if peer_evals else float("nan")
            peer_overhead = 1e6 * statistics.mean(o for _, o in peer_runs)
            ratio = mine["median_evals"] / peer_median if mine["median_evals"] else float("inf")
            ratios.append(ratio)
            print(f"{function:<11}{n:>4}{mine['median_evals']:>12.0f}{peer_median:>15.0f}{ratio:>8.3f}"
                  f"{mine['overhead_us_per_eval']:>14.2f}{peer_overhead:>14.1f}")
            rows.append((function, n, mine, peer_overhead))
    median_ratio = statistics.median(ratios)
    worst = max(ratios)
    overhead20 = statistics.mean(m["overhead_us_per_eval"] for f, n, m, _ in rows if n == 20)
    peer20 = statistics.mean(p for f, n, _, p in rows if n == 20)
    print(f"\nmedian ratio {median_ratio:.3f} (target <= 1.0), worst {worst:.3f} (target <= 1.15)")
    print(f"overhead at n = 20: mops {overhead20:.2f} us/eval (target <= 3), peer {peer20:.1f} us/eval "
          f"({peer20 / overhead20:.0f}x)")
    ok &= median_ratio <= 1.0 and worst <= 1.15 and overhead20 <= 3.0 and peer20 / overhead20 >= 10

    budget = 3000
    print(f"\n10-D ellipsoid, budget {budget}, median final value over {args.seeds} seeds (x0 = 3*1, sigma0 = 1)")
    finals = {}
    for name, extra in (("cmaes", []), ("hill_climbing", []), ("random_search", ["--set", "center=best"])):
        r = ours(args.mops, name, "ellipsoid", 10, args.seeds, 1e-300, ["--budget", str(budget), *extra])
        finals[name] = r["median_final"]
        print(f"  {name:<15}{finals[name]:>14.4g}")
    ordered = finals["cmaes"] < finals["hill_climbing"] < finals["random_search"]
    print(f"ordering CMA-ES < hill climbing < random search: {'yes' if ordered else 'NO'}")
    ok &= ordered
    print("\nall targets met" if ok else "\nTARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
