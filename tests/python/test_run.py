"""mops.run: records as Python objects, dict configs, and Ctrl-C."""
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import mops


def test_a_run_of_the_star_reads_back_as_python_objects(workdir, source):
    run = mops.run(source / "configs/experiments/draw_star.yaml", out=workdir / "run", progress=False)
    assert run.status == "completed" and run.success and run.best_cost <= 1
    assert run.result["task"] == "star" and run.result["best_cost"] == run.best_cost
    e = run.evaluations
    n = run.result["evaluations"]
    assert len(e["cost"]) == n and e["cost"].dtype == np.float64 and e["attempt"].dtype == np.int64
    assert e["ok"].dtype == bool and e["ok"].all()
    assert np.isclose(e["cost"].min(), run.best_cost, rtol=0, atol=0)
    assert len(e["params"][0]) == 13 and e["params"][0].dtype == np.float64  # attempt 1's program
    assert len(run.transcript) == 2 and run.transcript[0]["backend"] == "replay"
    assert workdir / "run" / "camera.png" in run.images
    assert run.html.exists() and "<h1>draw_star" in run.html.read_text()
    assert run.record["plugins"][0]["fingerprint"]
    assert mops.open_run(run.directory).best_cost == run.best_cost


def test_a_dict_config_resolves_like_a_file_in_the_working_directory(workdir):
    config = {"seed": 2, "defaults": {"optimizer": "cmaes"},
              "method": {"plugin": "bbo", "options": {"budget": 60, "dimension": 3}}}
    run = mops.run(config, overrides={"seed": 5}, out="out", progress=False)
    assert run.status == "completed" and run.result["evaluations"] == 60
    assert run.record["seed"] == 5
    assert not [p for p in os.listdir(workdir) if p.startswith(".mops-")]  # the temporary file is gone


def test_a_run_that_cannot_start_raises(workdir, source):
    with pytest.raises(mops.ConfigError):
        mops.run({"method": {"plugin": "bbo", "options": {"budget": -1}}}, out="x")
    with pytest.raises(mops.Error, match="already exists"):
        (workdir / "full").mkdir()
        (workdir / "full" / "f").write_text("")
        mops.run(source / "configs/experiments/bbo_ellipsoid.yaml", out=workdir / "full")


def test_ctrl_c_stops_the_run_cleanly_and_raises_keyboard_interrupt(workdir, source):
    handler = signal.getsignal(signal.SIGINT)
    timer = threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt, match="its record"):
            # Far more than 1.5 s of work: 20000 evaluations of the star, never stopping at the target.
            mops.run(source / "configs/experiments/draw_star.yaml", out=workdir / "run", progress=False,
                     overrides=["method.options.budget=20000", "method.options.stop_at_target=false",
                                "method.options.max_feedbacks=0", "llm.options.start=1"])
    finally:
        timer.cancel()
    assert time.monotonic() - start < 60
    record = json.loads((workdir / "run" / "run.json").read_text())
    assert record["status"] == "failed" and "stopped by a signal" in record["message"]
    result = json.loads((workdir / "run" / "result.json").read_text())
    assert 0 < result["evaluations"] < 20000  # what was evaluated is kept
    assert (workdir / "run" / "run.html").exists()
    assert signal.getsignal(signal.SIGINT) is handler  # Python's own handler is back


def test_the_gil_is_released_while_the_host_works(workdir, source):
    # A Python thread keeps counting while mops.run works (two evaluation threads, each taking the
    # GIL only for the Python task's cost): with the GIL held for the run it would count nothing.
    counted = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            counted[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = counted[0]
        run = mops.run(source / "examples/python/experiment.yaml", out=workdir / "run", progress=False,
                       overrides=["run.workers=2", "method.options.budget=60", "method.options.stop_at_target=false"])
        during = counted[0] - before
    finally:
        done.set()
        counter.join()
    assert run.status == "completed" and run.result["evaluations"] == 60
    assert during > 1000, during
