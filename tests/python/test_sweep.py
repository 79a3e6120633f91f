"""mops.sweep, mops.report, mops.program_run."""
import pytest
import yaml

import mops


def test_a_sweep_of_two_optimisers_and_its_report(workdir, source):
    sweep_file = workdir / "sweep.yaml"
    sweep_file.write_text(yaml.safe_dump({"description": "two optimisers", "base": str(source / "configs/experiments/bbo_ellipsoid.yaml"),
                                          "seeds": [1, 2], "axes": {"optimizer": ["cmaes", "random_search"]}}))
    s = mops.sweep(sweep_file, jobs=2, out=workdir / "sweep", overrides=["method.options.budget=200"])
    runs = s.runs
    assert len(runs) == 4 and all(r.status == "completed" for r in runs)
    assert all(r.result["evaluations"] == 200 for r in runs)
    assert s.html.exists()
    report = mops.report(s.directory)
    assert not report["missing"]
    groups = {g["compared"]: g for g in report["groups"]}
    assert set(groups) == {"optimizer=cmaes", "optimizer=random_search"}
    assert float(groups["optimizer=cmaes"]["cost_mean"]) < float(groups["optimizer=random_search"]["cost_mean"])
    assert report["markdown"].read_text().startswith("| runs of")
    with pytest.raises(mops.Error):
        mops.report(workdir / "nowhere")


def test_program_run_plans_and_scores_a_program(source):
    program = yaml.safe_load((source / "examples/triangle/replies.yaml").read_text())["replies"][0]
    program = program.split("```python\n")[1].split("```")[0]
    out = mops.program_run(program, environment="draw", task="star", params=[0.32, 0.22, 0.15] + [0.0] * 6)
    assert out["exit_code"] == 0, out["output"]
    assert "plan: 3 actions" in out["output"]
    assert len(out["outcome"]["strokes"]) == 3
    assert out["cost"] == 123456789.0  # a star of three lines: the wrong-count constant


def test_program_run_with_an_experiment_and_overrides(source):
    reply = yaml.safe_load((source / "assets/transcripts/draw_star_mops.yaml").read_text())["replies"][1]
    config = source / "configs/experiments/draw_star.yaml"
    plain = mops.program_run(reply, environment="draw", task="star")
    out = mops.program_run(reply, config=config)
    assert out["cost"] == plain["cost"] and "simulator kinematic" in out["output"]
    out = mops.program_run(reply, config=config, overrides=["task.options.target=50"])
    assert "(target 50)" in out["output"]
    with pytest.raises(mops.Error, match="unknown key 'bogus'"):
        mops.program_run(reply, config=config, overrides=["simulator.options.bogus=1"])
