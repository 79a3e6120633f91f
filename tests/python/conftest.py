"""Shared fixtures of the Python suite: the source tree, and a fresh working directory per test.
CTest runs it with PYTHONPATH=build/python (the package in the build tree)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("MOPS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path
