#!/usr/bin/python3
"""aula and ipopt side by side on the benchmark trajectory problems, and how aula's time grows with T.

Run from the repository root after scripts/setup.sh:

    /usr/bin/python3 benchmarks/solver_compare.py [--repeats 11] [--mops build/bin/mops]

Every solve is cold (from the problem's initial guess). Prints the median time, iterations and final
violations per problem and solver, the aula/ipopt speed-up, the growth exponent of aula's time in T
on the keyframes problem (T = 20, 40, 80, 160), and checks the targets of issue 4 (exit 1 if missed).

The targets are for one core, so every solve runs pinned to one CPU: --cpu N, or by default the
fastest of the CPUs this process may use (each is timed with the same short busy loop first; on
virtual machines one vCPU can be much slower than another, e.g. when its host core is shared).
"""
import argparse
import json
import math
import subprocess
import os
import sys
import time


def bench(mops, problem, solver, repeats, steps=0):
    cmd = [mops, "--quiet", "bench", "solver", "--problem", problem, "--solver", solver, "--repeats", str(repeats)]
    if steps:
        cmd += ["--steps", str(steps)]
    out = subprocess.run(cmd, capture_output=True, text=True)
    return json.loads(out.stdout)


def busy_loop_seconds(cpu):
    """Seconds of a fixed busy loop pinned to `cpu` (best of three)."""
    os.sched_setaffinity(0, {cpu})
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        s = 0
        for i in range(1_000_000):
            s += i
        best = min(best, time.perf_counter() - start)
    return best


def pin(requested):
    allowed = sorted(os.sched_getaffinity(0))
    speeds = {cpu: busy_loop_seconds(cpu) for cpu in allowed}
    fastest = min(speeds.values())
    print("CPUs (busy loop, relative to the fastest): " +
          ", ".join(f"cpu{c} {speeds[c] / fastest:.2f}" for c in allowed))
    cpu = requested if requested is not None else min(allowed, key=lambda c: speeds[c])
    if cpu not in speeds:
        sys.exit(f"--cpu {cpu}: this process may run on CPUs {allowed} only")
    os.sched_setaffinity(0, {cpu})  # inherited by every mops process started below
    print(f"every solve runs on cpu{cpu}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=11)
    ap.add_argument("--mops", default="build/bin/mops")
    ap.add_argument("--cpu", type=int, default=None, help="CPU to pin the solves to (default: the fastest allowed)")
    args = ap.parse_args()
    pin(args.cpu)
    targets = {"keyframes": 8.0, "push": 5.0, "surface_line": 5.0}
    ok = True
    print(f"{'problem':<11}{'solver':<7}{'T':>5}{'median ms':>11}{'iters':>7}{'max eq':>10}{'max ineq':>10}  status")
    medians = {}
    for problem in ("keyframes", "push", "surface_line"):
        for solver in ("aula", "ipopt"):
            r = bench(args.mops, problem, solver, args.repeats if solver == "aula" else max(3, args.repeats // 3))
            medians[(problem, solver)] = r["median_ms"]
            print(f"{problem:<11}{solver:<7}{r['steps']:>5}{r['median_ms']:>11.2f}{r['iterations']:>7}"
                  f"{r['max_eq_violation']:>10.1e}{r['max_ineq_violation']:>10.1e}  {r['status']}")
            if solver == "aula":
                ok &= r["status"] == "converged" and r["max_eq_violation"] <= 1e-4 and r["median_ms"] <= targets[problem]
    speedup = medians[("keyframes", "ipopt")] / medians[("keyframes", "aula")]
    print(f"\nkeyframes: aula is {speedup:.1f}x faster than ipopt (target >= 5x)")
    ok &= speedup >= 5
    times = []
    for steps in (20, 40, 80, 160):
        r = bench(args.mops, "keyframes", "aula", args.repeats, steps)
        times.append((steps, r["median_ms"]))
        print(f"  keyframes T = {steps:>3}: {r['median_ms']:8.2f} ms, {r['iterations']} iterations, {r['status']}")
    exponent = (math.log(times[-1][1]) - math.log(times[0][1])) / (math.log(times[-1][0]) - math.log(times[0][0]))
    print(f"time grows as T^{exponent:.2f} (target <= ~1.3)")
    ok &= exponent <= 1.35
    for problem, target in targets.items():
        print(f"target {problem}: aula <= {target} ms -> {'met' if medians[(problem, 'aula')] <= target else 'MISSED'}")
    print("\nall targets met" if ok else "\nTARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
