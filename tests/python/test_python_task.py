"""The `python` task plugin: a cost written in Python, in the command line and in this process."""
import json
import os
import subprocess

import numpy as np
import pytest
import yaml

import mops

TRIANGLE_REPLY = "examples/triangle/replies.yaml"


def triangle_experiment(workdir, source, task):
    config = {"seed": 1, "defaults": {"method": "mops", "optimizer": "cmaes", "solver": "aula", "simulator": "kinematic"},
              "llm": {"plugin": "replay", "options": {"transcript": str(source / TRIANGLE_REPLY)}},
              "environment": {"plugin": "draw"}, "task": task,
              "method": {"options": {"budget": 12, "max_feedbacks": 0}}}
    return config


def test_the_python_triangle_costs_what_the_cpp_triangle_costs_on_the_same_strokes(source, tmp_path):
    # examples/triangle (C++), built in the tree as a fixture plugin; the same task in Python.
    plugin_dir = os.environ["MOPS_TRIANGLE_PLUGIN_DIR"]
    program = source / "examples/triangle/replies.yaml"
    text = yaml.safe_load(program.read_text())["replies"][0].split("```python\n")[1].split("```")[0]
    rng = np.random.default_rng(7)
    x0 = [0.32, 0.22, 0.15, 0, 0, 0, 0, 0, 0]
    env = dict(os.environ, MOPS_PLUGIN_PATH=plugin_dir)
    compared = 0
    for k in range(6):
        x = list(np.asarray(x0) + (0 if k == 0 else rng.normal(0, 0.02, len(x0))))
        if k == 5:
            x[2] = 0.01  # a tiny triangle: the size penalty
        out = {}
        for name, task, options in (("cpp", "triangle", None),
                                    ("python", "python", {"file": str(source / "examples/python/triangle.py"),
                                                          "environment": "draw"})):
            json_file = tmp_path / ("%s_%d.json" % (name, k))
            args = [str(mops.executable()), "program", "run", "--program", str(tmp_path / "p.py"), "--environment",
                    "draw", "--task", task, "--params", json.dumps(x), "--json", str(json_file)]
            (tmp_path / "p.py").write_text(text)
            if options:
                args += ["--task-options", json.dumps(options)]
            r = subprocess.run(args, env=env, capture_output=True, text=True)
            assert json_file.exists(), r.stderr
            out[name] = json.loads(json_file.read_text())
        cpp, py = out["cpp"], out["python"]
        assert cpp["error"] == "" and py["error"] == "" and cpp["outcome"] == py["outcome"], (cpp, py)
        assert abs(cpp["cost"] - py["cost"]) <= 1e-12 * max(1.0, abs(cpp["cost"])), (k, cpp["cost"], py["cost"])
        assert cpp["terms"].keys() == py["terms"].keys()
        for term, value in cpp["terms"].items():
            assert abs(value - py["terms"][term]) <= 1e-12 * max(1.0, abs(value)), (k, term, value, py["terms"][term])
        compared += 1
    assert compared == 6


def test_a_python_task_runs_in_this_process_with_the_gil_released(workdir, source):
    task = {"plugin": "python", "options": {"file": str(source / "examples/python/triangle.py"), "environment": "draw"}}
    run = mops.run(triangle_experiment(workdir, source, task), out="run", progress=False)
    assert run.status == "completed", run.message
    e = run.evaluations
    assert e["ok"].all() and np.isfinite(e["cost"]).all() and len(e["cost"]) == 12
    assert "connectivity=" in e["terms"][0] and "interior_angle=" in e["terms"][0]
    assert run.result["max_error"] == 1500.0


def test_a_cost_that_raises_fails_its_evaluations_with_the_traceback_line(workdir, source):
    bad = workdir / "bad_task.py"
    bad.write_text('GOAL = "Draw something."\nTARGET = 1\n\n\ndef cost(outcome):\n    n = len(outcome["strokes"])\n'
                   '    raise ValueError("no good: %d strokes" % n)\n')
    task = {"plugin": "python", "options": {"file": str(bad), "environment": "draw"}}
    run = mops.run(triangle_experiment(workdir, source, task), out="run", progress=False)
    assert run.status == "completed"
    e = run.evaluations
    assert not e["ok"].any()
    assert "%s:7 in cost: ValueError: no good: 3 strokes" % bad in e["error"][0], e["error"][0]
    assert 'raise ValueError("no good: %d strokes" % n)' in e["error"][0]


def test_a_task_file_that_lacks_what_a_task_needs_is_refused_before_the_run(workdir, source):
    bad = workdir / "incomplete.py"
    bad.write_text("def cost(outcome):\n    return 0\n")
    task = {"plugin": "python", "options": {"file": str(bad), "environment": "draw"}}
    with pytest.raises(mops.Error, match="defines no GOAL.*defines no TARGET"):
        mops.run(triangle_experiment(workdir, source, task), out="run", progress=False)
    broken = workdir / "broken.py"
    broken.write_text("GOAL = 'x'\nTARGET = 1\ndef cost(outcome)\n    return 0\n")
    task["options"]["file"] = str(broken)
    with pytest.raises(mops.Error, match="broken.py:3: SyntaxError"):
        mops.run(triangle_experiment(workdir, source, task), out="run2", progress=False)


def test_a_bad_return_value_and_a_wrong_environment_are_named(workdir, source):
    odd = workdir / "odd.py"
    odd.write_text('GOAL = "x"\nTARGET = 1\ndef cost(outcome):\n    return "cheap"\n')
    task = {"plugin": "python", "options": {"file": str(odd), "environment": "draw"}}
    run = mops.run(triangle_experiment(workdir, source, task), out="run", progress=False)
    assert "must return a number" in run.evaluations["error"][0]
    task["options"]["environment"] = "push"
    with pytest.raises(mops.ConfigError, match="is for environment 'push'.*uses 'draw'"):
        mops.validate_config = None
        mops.run(triangle_experiment(workdir, source, task), out="run2", progress=False)
    declared = workdir / "declared.py"
    declared.write_text('ENVIRONMENT = "push"\nGOAL = "x"\nTARGET = 1\ndef cost(outcome):\n    return 1.0\n')
    task = {"plugin": "python", "options": {"file": str(declared), "environment": "draw"}}
    with pytest.raises(mops.Error, match="declares ENVIRONMENT = 'push'"):
        mops.run(triangle_experiment(workdir, source, task), out="run3", progress=False)
