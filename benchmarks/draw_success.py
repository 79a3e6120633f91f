#!/usr/bin/python3
"""The drawing domain's targets (issue 6): MOPS with CMA-ES and the replayed programs reaches the
success target of star, pentagon and hash in at least 4 of 5 seeds within 1000 evaluations per
attempt, CaP on the same tasks does not, and a 1000-evaluation star attempt takes <= 30 s wall.

    /usr/bin/python3 benchmarks/draw_success.py [--seeds 5] [--mops build/bin/mops]

Prints per task and seed the best cost, attempts and evaluations, the success counts, CaP's costs,
and the throughput of one star attempt with its split between program, solver, simulator and cost.
Exits 1 if a target is missed.
"""
import argparse
import json
import subprocess
import sys
import tempfile


def run(mops, config, *overrides):
    with tempfile.TemporaryDirectory() as tmp:
        out = f"{tmp}/run"
        subprocess.run([mops, "--quiet", "run", config, *overrides, "--out", out], check=True, capture_output=True)
        with open(f"{out}/result.json") as f:
            return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--mops", default="build/bin/mops")
    args = ap.parse_args()
    ok = True
    star_attempt = None
    for task in ("star", "pentagon", "hash"):
        successes = 0
        for seed in range(1, args.seeds + 1):
            r = run(args.mops, f"configs/experiments/draw_{task}.yaml", f"seed={seed}")
            successes += r["success"]
            print(f"mops {task:<9} seed {seed}: best {r['best_cost']:9.4f} (target {r['target']}) "
                  f"attempts {r['attempts']} evaluations {r['evaluations']} {'ok' if r['success'] else 'FAILED'}")
            if task == "star" and star_attempt is None:
                full = [a for a in r["per_attempt"] if a["evaluations"] >= 500]
                star_attempt = full[0] if full else None
        print(f"  {task}: {successes}/{args.seeds} seeds reach the target (need >= 4)")
        ok &= successes >= min(4, args.seeds)
        cap = run(args.mops, f"configs/experiments/draw_{task}_cap.yaml")
        print(f"  cap {task}: cost {cap['best_cost']:.4f} -> {'reaches' if cap['success'] else 'does not reach'} the target")
        ok &= not cap["success"]
    if star_attempt:
        w, n, s = star_attempt["wall_s"], star_attempt["evaluations"], star_attempt["seconds_in"]
        busy = sum(s.values())
        print(f"\nstar attempt: {n} evaluations in {w:.1f} s wall ({n / w:.0f} evaluations/s; target: 1000 in <= 30 s)")
        print("  CPU time split: " + ", ".join(f"{k} {100 * v / busy:.0f}%" for k, v in s.items()))
        ok &= w * 1000 / n <= 30
    print("\nall targets met" if ok else "\nTARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
