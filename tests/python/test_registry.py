"""mops.plugins, mops.describe, mops.validate (and ConfigError's fields)."""
import pytest

import mops


def test_plugins_lists_every_kind_and_filters_by_kind():
    everything = mops.plugins()
    kinds = {p["kind"] for p in everything}
    assert {"method", "llm", "optimizer", "solver", "simulator", "environment", "task"} <= kinds
    tasks = {p["name"]: p for p in mops.plugins("task")}
    assert tasks["star"]["environment"] == "draw"
    assert tasks["python"]["environment"] == "*"
    assert all(p["kind"] == "task" for p in tasks.values())
    assert tasks["star"]["library"].endswith("mops_task_star.so")
    with pytest.raises(ValueError, match="unknown plugin kind 'optimiser'"):
        mops.plugins("optimiser")


def test_describe_gives_the_option_schema_as_dicts():
    d = mops.describe("optimizer/cmaes")
    assert d["kind"] == "optimizer" and d["name"] == "cmaes"
    sigma0 = next(o for o in d["options"] if o["name"] == "sigma0")
    assert sigma0["type"] == "double" and sigma0["minimum"] == 0.0 and sigma0["default"] == "0.01"
    assert sigma0["allowed"] == "(0, inf)" and sigma0["description"]
    python = mops.describe("task/python")
    required = {o["name"] for o in python["options"] if o["required"]}
    assert required == {"file", "environment"}
    with pytest.raises(mops.Error, match="cmaes"):  # did you mean
        mops.describe("optimizer/cmaez")
    with pytest.raises(ValueError):
        mops.describe("cmaes")


def test_validate_returns_the_composed_experiment(source):
    v = mops.validate(source / "configs/experiments/draw_star.yaml", ["seed=3"])
    assert v["name"] == "draw_star" and v["method"] == "mops" and v["seed"] == 3
    assert v["plugins"]["task"] == "star" and "sigma0" in v["config"]


def test_a_bad_config_raises_config_error_with_file_line_and_column(workdir, source):
    bad = workdir / "bad.yaml"
    bad.write_text("description: a typo\nseed: 1\noptimizer:\n  plugin: cmaes\n  options:\n    sigma: 0.1\n"
                   "method:\n  plugin: bbo\n")
    with pytest.raises(mops.ConfigError) as caught:
        mops.validate(bad)
    e = caught.value
    assert e.file == str(bad) and e.line == 6 and e.column == 5, e.diagnostics
    assert "sigma" in e.problem and "sigma0" in e.problem  # the unknown key, and the closest valid one
    assert isinstance(e, mops.Error) and isinstance(e, RuntimeError)
    assert "%s:6:5" % bad in str(e)
    with pytest.raises(mops.ConfigError) as caught:
        mops.validate(source / "configs/experiments/draw_star.yaml", ["optimizer.options.sigma0=-1"])
    assert "out of range" in caught.value.problem and "sigma0=-1" in caught.value.file
    with pytest.raises(TypeError):
        mops.validate(source / "configs/experiments/draw_star.yaml", "seed=2")
