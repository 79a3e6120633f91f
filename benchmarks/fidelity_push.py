#!/usr/bin/python3
"""Sim-to-sim on pushing: the same candidates played by `quasistatic` and by `mujoco`.

For each push task, the corrected program of its shipped MOPS transcript (the last reply) is run at
its initial guess and at N-1 candidates around it (every parameter moved by N(0, sigma), seed fixed),
through `mops program run --json` once per simulator (same plan: the solver's part is identical).
Per candidate: both costs, whether quasistatic let a contact pass through, the final-pose error of the movable bodies (mean planar distance and mean
|yaw difference| between the two simulators' final poses) and each simulator's time (the rollout's
`simulate_s`, the simulation alone). Then per task: Spearman's rank correlation of the costs, the
median final-pose error, the median simulation time each way and their ratio, and a log-log scatter
figure (gnuplot) in --out.

    /usr/bin/python3 benchmarks/fidelity_push.py [--n 200] [--sigma 0.02] [--out fidelity_push]
        [--tasks circle,line,wall] [--quasistatic-options "{pusher_friction: 0.5}"]
"""
import argparse
import json
import math
import os
import random
import re
import statistics
import subprocess
import sys
import tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fidelity_draw import scatter, spearman  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENVIRONMENT = {"circle": "push", "line": "push", "wall": "push_wall"}


def reply_file(task, directory):
    with open(os.path.join(ROOT, "assets", "transcripts", f"push_{task}_mops.yaml")) as f:
        reply = yaml.safe_load(f)["replies"][-1]
    path = os.path.join(directory, f"{task}.md")
    with open(path, "w") as f:
        f.write(reply)
    return path


def initial_guess(mops, program, environment):
    p = subprocess.run([mops, "-q", "program", "run", "--program", program, "--environment", environment],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"{program}: {p.stderr}")
    return [float(v) for v in re.findall(r"^  \S+ = (\S+)$", p.stdout, re.M)]


def evaluate(mops, program, task, x, simulator, options, directory):
    out = os.path.join(directory, "e.json")
    cmd = [mops, "-q", "program", "run", "--program", program, "--environment", ENVIRONMENT[task],
           "--task", f"push_{task}", "--simulator", simulator, "--params", json.dumps(x), "--json", out]
    if options:
        cmd += ["--simulator-options", options]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}:\n{p.stderr}")
    with open(out) as f:
        return json.load(f)


def pose_error(a, b):
    """Mean planar distance (m) and mean |yaw difference| (rad) over the bodies both outcomes moved or could."""
    da, dy = [], []
    bodies_b = {x["name"]: x for x in (b.get("outcome") or {}).get("bodies", [])}
    for x in (a.get("outcome") or {}).get("bodies", []):
        y = bodies_b.get(x["name"])
        if y is None or x["name"] in ("table", "wall"):
            continue
        da.append(math.hypot(x["position"][0] - y["position"][0], x["position"][1] - y["position"][1]))
        d = (x["yaw"] - y["yaw"] + math.pi) % (2 * math.pi) - math.pi
        dy.append(abs(d))
    return (statistics.mean(da) if da else float("nan"), statistics.mean(dy) if dy else float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=200, help="candidates per task (the first is the initial guess)")
    ap.add_argument("--sigma", type=float, default=0.02)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tasks", default="circle,line,wall")
    ap.add_argument("--out", default="fidelity_push")
    ap.add_argument("--quasistatic-options", default="", help="inline YAML map of quasistatic's options")
    ap.add_argument("--mops", default=os.path.join(ROOT, "build", "bin", "mops"))
    a = ap.parse_args()
    tasks = a.tasks.split(",")
    os.makedirs(a.out, exist_ok=True)
    rng = random.Random(a.seed)
    rows = {t: [] for t in tasks}
    with tempfile.TemporaryDirectory() as tmp:
        for task in tasks:
            program = reply_file(task, tmp)
            x0 = initial_guess(a.mops, program, ENVIRONMENT[task])
            for c in range(a.n):
                x = x0 if c == 0 else [v + rng.gauss(0, a.sigma) for v in x0]
                q = evaluate(a.mops, program, task, x, "quasistatic", a.quasistatic_options, tmp)
                m = evaluate(a.mops, program, task, x, "mujoco", "", tmp)
                dist, yaw = pose_error(q, m)
                rows[task].append((q, m, dist, yaw))
                if c < 5 or c % 50 == 0:
                    print(f"{task} #{c}: quasistatic {q['cost']:.4g}, mujoco {m['cost']:.4g}, final poses {dist * 100:.2f} cm "
                          f"/ {math.degrees(yaw):.1f} deg apart, simulation {q['simulate_s'] * 1e3:.1f} ms vs "
                          f"{m['simulate_s'] * 1e3:.1f} ms", flush=True)
            r = rows[task]
            qs = [x[0]["simulate_s"] for x in r]
            ms = [x[1]["simulate_s"] for x in r]
            tq, tm = sum(qs), sum(ms)
            # Where the planar model gave up on a contact (a shape coming down on a block's top, or a
            # second pusher on a held block): the likeliest places for the two simulators to part.
            passed = sum("passed through" in (x[0].get("simulator_message") or "") for x in r)
            print(f"{task}: Spearman {spearman([x[0]['cost'] for x in r], [x[1]['cost'] for x in r]):.2f} over {len(r)} "
                  f"candidates ({passed} with a contact quasistatic passed through); median final-pose error {statistics.median(x[2] for x in r) * 100:.2f} cm, "
                  f"{math.degrees(statistics.median(x[3] for x in r)):.1f} deg; simulation per candidate: median "
                  f"{statistics.median(qs) * 1e3:.1f} ms quasistatic, {statistics.median(ms) * 1e3:.1f} ms mujoco; "
                  f"total {tq:.2f} s vs {tm:.2f} s (mujoco / quasistatic = {tm / tq:.1f}x)", flush=True)
    scatter(a.out, "fidelity_push", {f"push_{t}": [(q["cost"], m["cost"]) for q, m, _, _ in rows[t]] for t in tasks},
            "quasistatic cost", "mujoco cost", "the same push candidates in both simulators")

if __name__ == "__main__":
    main()
