#!/usr/bin/python3
"""What a cost written in Python costs: the triangle task in C++ (examples/triangle, built in the tree
as a test fixture) and in Python (examples/python/triangle.py), side by side in one run.

Both run the same experiment (examples/python/experiment.yaml: the triangle's replayed program,
CMA-ES, aula, kinematic; same seed, so the same strokes), three ways: `mops run` with the C++ task,
`mops run` with the Python task (the plugin starts an interpreter in the process), and `mops.run`
from this Python process (the interpreter is this one; the GIL is released while C++ works and taken
per cost). Per way: the median time per evaluation inside the task's Cost (evaluations.csv's cost_s),
the whole evaluation's wall time, and the run's wall time; then the ratio Python / C++ per cost.
With --callgrind, also the instructions per Cost call (callgrind, collection on inside
mops::Task::Cost only), a figure this noisy machine cannot blur.

    /usr/bin/python3 benchmarks/python_task.py [--budget 300] [--repeats 3] [--callgrind]
"""
import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build")
MOPS = os.path.join(BUILD, "bin", "mops")
FIXTURE = os.path.join(BUILD, "tests", "fixtures", "triangle")
EXPERIMENT = os.path.join(ROOT, "examples", "python", "experiment.yaml")
CPP_TASK = ["task.plugin=triangle", "task.options={}"]
# The whole budget (no stop at the target), one attempt, one worker: the same work every way.
FIXED = ["method.options.stop_at_target=false", "method.options.max_feedbacks=0", "run.workers=1"]


def per_evaluation(run_dir):
    with open(os.path.join(run_dir, "evaluations.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    cost = [float(r["cost_s"]) for r in rows if r["ok"] == "1"]
    seconds = [float(r["seconds"]) for r in rows if r["ok"] == "1"]
    return len(rows), statistics.median(cost), statistics.median(seconds)


def cli_run(out, overrides, budget, prefix=()):
    env = dict(os.environ, MOPS_PLUGIN_PATH=FIXTURE)
    args = list(prefix) + [MOPS, "--quiet", "run", EXPERIMENT, "--out", out] + FIXED + ["method.options.budget=%d" % budget] + overrides
    start = time.perf_counter()
    r = subprocess.run(args, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if r.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(args), r.stderr[-3000:]))
    return wall


def callgrind_instructions(tmp, overrides, budget):
    """Instructions inside mops::Task::Cost per call (callgrind, collection toggled on in it)."""
    out = os.path.join(tmp, "cg_%d" % len(os.listdir(tmp)))
    prefix = ["valgrind", "--tool=callgrind", "--collect-atstart=no", "--toggle-collect=mops::Task::Cost*",
              "--callgrind-out-file=" + out + ".cg", "--trace-children=no"]
    cli_run(out, overrides, budget, prefix)
    n, _, _ = per_evaluation(out)
    text = subprocess.run(["callgrind_annotate", out + ".cg"], capture_output=True, text=True).stdout
    m = re.search(r"([\d,]+)\s+\(100\.0%\)\s+PROGRAM TOTALS", text) or re.search(r"([\d,]+)\s+PROGRAM TOTALS", text)
    total = int(m.group(1).replace(",", "")) if m else float("nan")
    return total / n, n


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--budget", type=int, default=300)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--callgrind", action="store_true")
    a = p.parse_args()
    if not os.path.isdir(FIXTURE):
        sys.exit("no %s: build the tests (the C++ triangle is their fixture)" % FIXTURE)
    sys.path.insert(0, os.path.join(BUILD, "python"))
    import mops

    tmp = tempfile.mkdtemp(prefix="mops-python-task-")
    ways = {"C++ task (mops run)": [], "Python task (mops run)": [], "Python task (mops.run)": []}
    try:
        for k in range(a.repeats):  # interleaved, so drift hits every way alike
            for way in ways:
                out = os.path.join(tmp, "%d_%d" % (k, list(ways).index(way)))
                if way.startswith("C++"):
                    wall = cli_run(out, CPP_TASK, a.budget)
                elif "mops run" in way:
                    wall = cli_run(out, [], a.budget)
                else:
                    start = time.perf_counter()
                    mops.run(EXPERIMENT, overrides=FIXED + ["method.options.budget=%d" % a.budget], out=out,
                             progress=False)
                    wall = time.perf_counter() - start
                n, cost_s, seconds = per_evaluation(out)
                ways[way].append((n, cost_s, seconds, wall))
        print("%d evaluations per run, %d repeats, 1 worker, interleaved; medians:" % (ways["C++ task (mops run)"][0][0], a.repeats))
        print("%-26s %14s %18s %10s" % ("", "cost us/eval", "evaluation ms", "run s"))
        medians = {}
        for way, rows in ways.items():
            cost = statistics.median(r[1] for r in rows) * 1e6
            seconds = statistics.median(r[2] for r in rows) * 1e3
            wall = statistics.median(r[3] for r in rows)
            medians[way] = cost
            print("%-26s %14.1f %18.3f %10.2f" % (way, cost, seconds, wall))
        base = medians["C++ task (mops run)"]
        for way in list(ways)[1:]:
            print("%s / C++ per cost: %.1fx (+%.1f us per evaluation)" % (way, medians[way] / base, medians[way] - base))
        if a.callgrind:
            budget = min(a.budget, 40)
            cpp, n = callgrind_instructions(tmp, CPP_TASK, budget)
            py, _ = callgrind_instructions(tmp, [], budget)
            print("callgrind, %d evaluations: %.0f instructions per Cost call in C++, %.0f in Python (%.1fx)" %
                  (n, cpp, py, py / cpp))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
