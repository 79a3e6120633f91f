#!/usr/bin/python3
"""Sim-to-sim on drawing: the same candidates played by `kinematic` and by `simbody`.

For each drawing task, the corrected program of its shipped MOPS transcript (the last reply) is run at
its initial guess and at N-1 candidates around it (every parameter moved by N(0, sigma), seed fixed),
through `mops program run --json` once per simulator. Per candidate: both costs, the stroke deviation
(the largest distance in pixels between corresponding stroke ends, or the stroke counts when they
differ), simbody's peak torque as a fraction of the joint's effort (1 - that is the torque margin),
its tracking error and peak pen force. Then Spearman's rank correlation of the costs per task, the CPU
per plan each way, and a log-log scatter figure (gnuplot) in --out.

    /usr/bin/python3 benchmarks/fidelity_draw.py [--n 5] [--sigma 0.01] [--out fidelity_draw]
        [--preset simbody] [--simbody-options "{servo_frequency: 30}"] [--runs RUN_DIR ...]

simbody's options are those of configs/simulator/<--preset>.yaml (the felt-tip `simbody`, or
`simbody_hard`), then --simbody-options on top. With --runs, the candidates are instead the --n best
distinct candidates (by the screening cost) of each run directory, with that run's program (the
attempt that found its best): e.g. the runs of `mops run configs/experiments/draw_<task>.yaml`.
"""
import argparse
import csv
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TASKS = ["star", "pentagon", "hash"]


def reply_file(task, directory):
    with open(os.path.join(ROOT, "assets", "transcripts", f"draw_{task}_mops.yaml")) as f:
        reply = yaml.safe_load(f)["replies"][-1]
    path = os.path.join(directory, f"{task}.md")
    with open(path, "w") as f:
        f.write(reply)
    return path


def initial_guess(mops, program):
    p = subprocess.run([mops, "-q", "program", "run", "--program", program, "--environment", "draw"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"{program}: {p.stderr}")
    values = re.findall(r"^  \S+ = (\S+)$", p.stdout, re.M)
    return [float(v) for v in values]


def evaluate(mops, program, task, x, simulator, options, directory):
    out = os.path.join(directory, "e.json")
    cmd = [mops, "-q", "program", "run", "--program", program, "--environment", "draw", "--task", task,
           "--simulator", simulator, "--params", json.dumps(x), "--json", out]
    if options:
        cmd += ["--simulator-options", options]
    t = time.process_time()
    before = os.times()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    after = os.times()
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}:\n{p.stderr}")
    with open(out) as f:
        r = json.load(f)
    r["cpu"] = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    return r


def ends(outcome):
    pts = []
    for s in (outcome or {}).get("strokes", []):
        a = s["start"]
        pts.append((a, [a[0] + s["vector"][0], a[1] + s["vector"][1]]))
    return pts


def deviation(a, b):
    ea, eb = ends(a), ends(b)
    if len(ea) != len(eb):
        return f"{len(ea)} vs {len(eb)} strokes"
    d = 0.0
    for (a0, a1), (b0, b1) in zip(ea, eb):
        for p, q in ((a0, b0), (a1, b1)):
            d = max(d, ((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5)
    return f"{d:.2f} px"


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2
        i = j + 1
    return r


def spearman(a, b):
    if len(a) < 2:
        return float("nan")
    ra, rb = ranks(a), ranks(b)
    ma, mb = sum(ra) / len(ra), sum(rb) / len(rb)
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    va = sum((x - ma) ** 2 for x in ra) ** 0.5
    vb = sum((y - mb) ** 2 for y in rb) ** 0.5
    return cov / (va * vb) if va and vb else float("nan")


def scatter(directory, name, series, xlabel, ylabel, title):
    """Writes <name>.dat (one block of x y lines per series) and, with gnuplot, a log-log <name>.png."""
    data = os.path.join(directory, f"{name}.dat")
    with open(data, "w") as f:
        for label, points in series.items():
            f.write(f"# {label}: {xlabel}, {ylabel}\n")
            for x, y in points:
                f.write(f"{x:.10g} {y:.10g}\n")
            f.write("\n\n")
    if not shutil.which("gnuplot"):
        return
    png = os.path.join(directory, f"{name}.png")
    script = os.path.join(directory, f"{name}.gp")
    with open(script, "w") as f:
        f.write(f"set terminal pngcairo size 640,480\nset output '{png}'\n"
                f"set logscale xy\nset xlabel '{xlabel}'\nset ylabel '{ylabel}'\nset key top left\nset title '{title}'\n"
                "plot " + ", ".join(f"'{data}' index {i} title '{label}' with points pt 7 ps 0.5"
                                    for i, label in enumerate(series)) + ", x title 'equal' with lines dt 2\n")
    subprocess.run(["gnuplot", script], check=False)
    print(f"figure: {png}")


def preset_options(name, extra):
    with open(os.path.join(ROOT, "configs", "simulator", f"{name}.yaml")) as f:
        preset = yaml.safe_load(f)
    if preset.get("plugin") != "simbody":
        sys.exit(f"configs/simulator/{name}.yaml: plugin is {preset.get('plugin')!r}, not simbody")
    options = dict(preset.get("options") or {})
    if extra:
        options.update(yaml.safe_load(extra) or {})
    for key, value in options.items():  # PyYAML reads YAML 1.1: 1.0e6 (no sign) is a string to it
        if isinstance(value, str):
            try:
                options[key] = float(value)
            except ValueError:
                pass
    return json.dumps(options) if options else ""


def run_candidates(run, n, directory):
    """The run's task, its best attempt's program (written as a reply) and its n best distinct
    screened candidates' parameters, best first."""
    with open(os.path.join(run, "result.json")) as f:
        result = json.load(f)
    attempt = result["per_attempt"][result["best_attempt"] - 1]
    program = os.path.join(directory, f"run{len(os.listdir(directory))}.md")
    with open(program, "w") as f:
        f.write("```python\n" + attempt["program"] + "\n```\n")
    rows = []
    with open(os.path.join(run, "evaluations.csv"), newline="") as f:
        for r in csv.DictReader(f):
            if int(r["attempt"]) == result["best_attempt"] and r.get("stage", "screen") == "screen" and r["ok"] == "1":
                rows.append((float(r["cost"]), int(r["index"]), r["params"]))
    rows.sort()
    chosen, seen = [], set()
    for cost, index, params in rows:
        if params in seen:
            continue
        seen.add(params)
        chosen.append([float(v) for v in params.split(";")])
        if len(chosen) == n:
            break
    return result["task"], program, chosen


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=5, help="candidates per task (the first is the initial guess)")
    ap.add_argument("--sigma", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="fidelity_draw")
    ap.add_argument("--preset", default="simbody", help="the configs/simulator preset whose options simbody takes")
    ap.add_argument("--simbody-options", default="", help="inline YAML map of simbody's options, over the preset's")
    ap.add_argument("--runs", nargs="*", default=[], help="run directories: their best candidates instead")
    ap.add_argument("--mops", default=os.path.join(ROOT, "build", "bin", "mops"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rng = random.Random(a.seed)
    options = preset_options(a.preset, a.simbody_options)
    print(f"simbody options: {options or '{}'}")
    rows = []
    tasks = []
    with tempfile.TemporaryDirectory() as tmp:
        if a.runs:
            work = [run_candidates(run, a.n, tmp) for run in a.runs]
        else:
            work = []
            for task in TASKS:
                program = reply_file(task, tmp)
                x0 = initial_guess(a.mops, program)
                work.append((task, program, [x0 if c == 0 else [v + rng.gauss(0, a.sigma) for v in x0] for c in range(a.n)]))
        for task, program, candidates in work:
            if task not in tasks:
                tasks.append(task)
            kin, sb = [], []
            for c, x in enumerate(candidates):
                k = evaluate(a.mops, program, task, x, "kinematic", "", tmp)
                s = evaluate(a.mops, program, task, x, "simbody", options, tmp)
                kin.append(k["cost"])
                sb.append(s["cost"])
                rows.append((task, c, k, s))
                print(f"{task} #{c}: kinematic {k['cost']:.4g}, simbody {s['cost']:.4g}, strokes {deviation(k['outcome'], s['outcome'])}, "
                      f"torque margin {1 - s['peak_torque_ratio']:.2f}, tracking error {s['max_tracking_error'] * 1e3:.2f} mrad, "
                      f"peak pen force {s['peak_contact_force']:.3g} N, CPU {k['cpu']:.2f} s vs {s['cpu']:.2f} s", flush=True)
            print(f"{task}: Spearman rank correlation of the costs {spearman(kin, sb):.2f} over {len(candidates)} candidates")
    scatter(a.out, "fidelity_draw", {task: [(k["cost"], s["cost"]) for t, c, k, s in rows if t == task] for task in tasks},
            "kinematic cost", "simbody cost", "the same candidates in both simulators")

if __name__ == "__main__":
    main()
