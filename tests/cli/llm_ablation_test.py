#!/usr/bin/python3
"""The paper's LLM ablation sweep (configs/paper/llm_ablation_push.yaml, Table 1) against a local
OpenAI-compatible server (tests/fixtures/fake_openai_server.py --replies) that answers each model
from its replies in tests/fixtures/llm_ablation_replies.yaml: the base URL comes from
$MOPS_LLM_BASE_URL, the key from $OPENAI_API_KEY, the model from the sweep's axis. A tiny budget per
run (the table is about the first program); `mops report` must give each model its "first program
ran" rate: 5/5 for the three whose program follows the prompt, 0/5 for the five that do not."""

import argparse
import csv
import os
import subprocess
import sys
import tempfile

parser = argparse.ArgumentParser()
parser.add_argument("--mops", required=True)
parser.add_argument("--source", required=True)
args = parser.parse_args()

fixtures = os.path.join(args.source, "tests", "fixtures")
server = subprocess.Popen(["/usr/bin/python3", os.path.join(fixtures, "fake_openai_server.py"),
                           "--replies", os.path.join(fixtures, "llm_ablation_replies.yaml")],
                          stdout=subprocess.PIPE, text=True)
failures = []


def expect(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL: " + what)


try:
    port = int(server.stdout.readline())
    env = dict(os.environ, MOPS_LLM_BASE_URL=f"http://127.0.0.1:{port}/v1", OPENAI_API_KEY="sk-test")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweep")
        config = os.path.join(args.source, "configs", "paper", "llm_ablation_push.yaml")
        run = subprocess.run([args.mops, "sweep", config, "--jobs", "2", "--out", out, "method.options.budget=2",
                              "run.workers=1"], env=env, capture_output=True, text=True, timeout=600)
        expect(run.returncode == 0, f"mops sweep exited {run.returncode}: {run.stderr[-2000:]}")
        report = subprocess.run([args.mops, "report", out], capture_output=True, text=True, timeout=300)
        expect(report.returncode == 0, f"mops report exited {report.returncode}: {report.stderr[-2000:]}")
        rows = {}
        with open(os.path.join(out, "report.csv"), newline="", encoding="utf-8") as f:
            for row in csv.DictReader(f):
                rows[row["legend"]] = row
        ran = {"GPT-4o-mini", "GPT-4-turbo", "DeepSeek-R1"}
        failed = {"GPT-3.5-turbo", "Qwen2.5-14B-Instruct-1M", "Qwen2.5-Coder-32B-Instruct", "Qwen2.5-VL-72B-Instruct",
                  "Qwen2-VL-7B-Instruct"}
        expect(set(rows) == ran | failed, f"one row per model: {sorted(rows)}")
        for legend, row in rows.items():
            expect(row["runs"] == "5", f"{legend}: 5 runs, got {row['runs']}")
            want = "1" if legend in ran else "0"
            expect(row["first_program_ran_rate"] == want,
                   f"{legend}: first program ran {row['first_program_ran_rate']}, expected {want}")
        with open(os.path.join(out, "report.md"), encoding="utf-8") as f:
            md = f.read()
        expect("first program ran" in md and "| 5/5 |" in md and "| 0/5 |" in md, "report.md shows the rates")
        # What a failing model's run recorded: the program's error, for people and the LLM.
        transcripts = []
        for d in sorted(os.listdir(out)):
            path = os.path.join(out, d, "transcript.jsonl")
            if os.path.exists(path):
                with open(path, encoding="utf-8") as f:
                    transcripts.append(f.read())
        expect(any("move_block" in t for t in transcripts), "the hallucinated skill reached a transcript")
finally:
    server.kill()

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
