#!/usr/bin/python3
"""What one evaluation costs, end to end, through `mops run`: CPU per evaluation, wall time of a
budget with 1 and 2 workers and the speed-up between them, beside a fixed CPU loop timed in the
same run (the stable figure on a noisy VM), and optionally instructions per evaluation (callgrind).

Each task runs the corrected program of its shipped replay transcript (the transcript's last reply,
written to a temporary one-reply transcript) for exactly `--evals` evaluations: one attempt, no
feedback, no stop at the target, so every run evaluates the same program the same number of times.

    /usr/bin/python3 benchmarks/evaluations.py                      # draw_star and push_line
    /usr/bin/python3 benchmarks/evaluations.py --tasks draw_star --evals 1000 --repeats 3
    /usr/bin/python3 benchmarks/evaluations.py --tasks draw_star --callgrind
    /usr/bin/python3 benchmarks/evaluations.py --tasks draw_star --callgrind --callgrind-budgets 13,1000
    /usr/bin/python3 benchmarks/evaluations.py --tasks draw_star --workers 1 --repeats 3 \
        --versus run.validate.simulator=simbody --versus run.validate.top_k=5   # what validation costs

`--versus` runs every measurement a second time with those overrides added, alternating the two
within each repeat, and prints the ratios (CPU of the process tree, attempt wall) side by side.

CPU is the whole process tree's (the host and its sandboxed program workers: resource.RUSAGE_CHILDREN
around each run). Instructions (callgrind) are the host process only, per evaluation from the
difference of two budgets, so start-up and plugin loading cancel out.
"""
import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TASKS = {
    "draw_star": "configs/experiments/draw_star.yaml",
    "draw_pentagon": "configs/experiments/draw_pentagon.yaml",
    "draw_hash": "configs/experiments/draw_hash.yaml",
    "push_line": "configs/experiments/push_line.yaml",
    "push_circle": "configs/experiments/push_circle.yaml",
    "push_wall": "configs/experiments/push_wall.yaml",
}


def fixed_loop_cpu():
    """CPU seconds of a fixed 10^7-iteration Python loop (the unit of the ratios)."""
    t = time.process_time()
    s = 0
    for i in range(10_000_000):
        s += i
    return time.process_time() - t


def one_reply_transcript(config, directory):
    with open(os.path.join(ROOT, config)) as f:
        experiment = yaml.safe_load(f)
    transcript = os.path.normpath(os.path.join(ROOT, os.path.dirname(config),
                                               experiment["llm"]["options"]["transcript"]))
    with open(transcript) as f:
        replies = yaml.safe_load(f)["replies"]
    path = os.path.join(directory, os.path.basename(transcript))
    with open(path, "w") as f:
        yaml.safe_dump({"replies": [replies[-1]]}, f)
    return path


def overrides(transcript, evals, workers, extra):
    return [f"llm.options.transcript={transcript}", "method.options.max_feedbacks=0",
            f"method.options.budget={evals}", "method.options.stop_at_target=false",
            f"run.workers={workers}"] + extra


def run(mops, config, args, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run([mops, "run", os.path.join(ROOT, config), "--out", out] + args,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit(f"mops run {config} failed:\n{p.stderr[-3000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(os.path.join(out, "result.json")) as f:
        result = json.load(f)
    attempt = result["per_attempt"][0]
    with open(os.path.join(out, "evaluations.csv")) as f:
        rows = list(csv.DictReader(f))
    return {"wall": wall, "cpu": cpu, "attempt_wall": attempt["wall_s"], "evals": attempt["evaluations"],
            "best": result["best_cost"], "seconds_in": attempt["seconds_in"],
            "in_evaluations": sum(float(r["seconds"]) for r in rows),
            "iterations": sum(int(r["solve_iterations"]) for r in rows)}


def callgrind_instructions(mops, config, args, out):
    cg = out + ".cg"
    p = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", mops, "run",
                        os.path.join(ROOT, config), "--out", out] + args,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"callgrind run failed:\n{p.stderr[-3000:]}")
    with open(cg) as f:
        for line in f:
            if line.startswith("summary:") or line.startswith("totals:"):
                return int(line.split()[1])
    sys.exit("no totals in " + cg)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tasks", default="draw_star,push_line", help="comma-separated: " + ", ".join(TASKS))
    ap.add_argument("--evals", type=int, default=0, help="evaluations per run (default: draw 1000, push 300)")
    ap.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    ap.add_argument("--repeats", type=int, default=1, help="runs per task and worker count (the median is kept)")
    ap.add_argument("--callgrind", action="store_true", help="also count instructions per evaluation (1 worker)")
    ap.add_argument("--callgrind-budgets", default="",
                    help="the two budgets whose difference callgrind counts, e.g. 13,1000 (a whole attempt: "
                         "what a full run costs; ~8 min for draw_star); default evals/20,evals/10 (the first "
                         "generations only, where warm starts save least)")
    ap.add_argument("--mops", default=os.path.join(ROOT, "build", "bin", "mops"))
    ap.add_argument("--set", action="append", default=[], help="an extra override, key=value (repeatable)")
    ap.add_argument("--versus", action="append", default=[],
                    help="overrides of a second setting measured beside the first (repeatable)")
    a = ap.parse_args()
    workers = [int(w) for w in a.workers.split(",")]
    print(f"fixed loop (10^7 Python iterations): {fixed_loop_cpu():.3f} s CPU")
    with tempfile.TemporaryDirectory() as tmp:
        for task in a.tasks.split(","):
            config = TASKS[task]
            evals = a.evals or (300 if task.startswith("push") else 1000)
            transcript = one_reply_transcript(config, tmp)
            by_workers = {}
            settings = [("", a.set)] + ([(" versus", a.set + a.versus)] if a.versus else [])
            for w in workers:
                runs = {name: [] for name, _ in settings}
                for r in range(a.repeats):
                    for name, extra in settings:
                        loop = fixed_loop_cpu()
                        m = run(a.mops, config, overrides(transcript, evals, w, extra),
                                os.path.join(tmp, f"{task}_{w}_{r}{name.strip()}"))
                        m["loop"] = loop
                        runs[name].append(m)
                kept = {}
                for name, _ in settings:
                    runs[name].sort(key=lambda m: m["attempt_wall"])
                    m = kept[name] = runs[name][len(runs[name]) // 2]
                    per = m["cpu"] / m["evals"]
                    s = m["seconds_in"]
                    print(f"{task}{name} workers {w}: {m['evals']} evaluations, attempt wall {m['attempt_wall']:.2f} s "
                          f"(process {m['wall']:.2f} s), CPU {per * 1e3:.2f} ms/evaluation = {per / m['loop']:.4f} of "
                          f"the fixed loop ({m['loop']:.3f} s), best cost {m['best']:.6g}; in: program "
                          f"{s['program']:.2f} s, solver {s['solver']:.2f} s, simulator {s['simulator']:.2f} s, "
                          f"cost {s['cost']:.2f} s; evaluations took {m['in_evaluations']:.2f} s of thread time "
                          f"({m['in_evaluations'] / (w * m['attempt_wall']):.0%} of {w} worker(s) x attempt wall), "
                          f"{m['iterations']} solver iterations")
                by_workers[w] = kept[""]
                if a.versus:
                    cpu = [v["cpu"] / b["cpu"] for b, v in zip(runs[""], runs[" versus"])]
                    wall = [v["attempt_wall"] / b["attempt_wall"] for b, v in zip(runs[""], runs[" versus"])]
                    print(f"{task} workers {w}: versus {' '.join(a.versus)} / without, per repeat: CPU "
                          f"{', '.join(f'{x:.3f}' for x in cpu)}; attempt wall {', '.join(f'{x:.3f}' for x in wall)}")
            if 1 in by_workers:
                for w in workers:
                    if w > 1:
                        print(f"{task} speed-up 1 -> {w} workers: "
                              f"{by_workers[1]['attempt_wall'] / by_workers[w]['attempt_wall']:.2f}x (attempt wall)")
            if a.callgrind:
                small, large = max(2, evals // 20), max(4, evals // 10)
                if a.callgrind_budgets:
                    small, large = (int(v) for v in a.callgrind_budgets.split(","))
                counts = [callgrind_instructions(a.mops, config, overrides(transcript, n, 1, a.set),
                                                 os.path.join(tmp, f"{task}_cg{n}")) for n in (small, large)]
                print(f"{task} instructions per evaluation (host process, callgrind, budgets {small} and {large}): "
                      f"{(counts[1] - counts[0]) / (large - small):.4g}")


if __name__ == "__main__":
    main()
