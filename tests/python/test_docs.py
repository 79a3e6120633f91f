"""docs/python.md runs as written: every ```python block, in order, in one namespace, from a working
directory that looks like the top of the source tree (configs/ and examples/ linked in)."""
import os
import re

import pytest


def test_the_python_walk_through_runs(source, workdir):
    for name in ("configs", "examples", "assets"):
        os.symlink(source / name, workdir / name)
    text = (source / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 6
    try:
        import matplotlib  # noqa: F401
        has_matplotlib = True
    except ImportError:
        has_matplotlib = False
    namespace = {}
    ran = 0
    for block in blocks:
        if "matplotlib" in block and not has_matplotlib:
            continue  # the plot needs python3-matplotlib, which the project does not install
        exec(compile(block, "docs/python.md block %d" % ran, "exec"), namespace)
        ran += 1
    assert namespace["run"].success
    assert namespace["triangle"].status == "completed" and namespace["lines"].status == "completed"
    assert len(namespace["sweep"].runs) == 6
    assert namespace["report"]["html"].exists()
    assert namespace["out"]["cost"] == 123456789.0
    if has_matplotlib:
        assert (workdir / "runs-python" / "star_cost.png").stat().st_size > 0
