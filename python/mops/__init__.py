"""mops from Python: run experiments, sweeps and reports, and read their records.

    import mops
    run = mops.run("configs/experiments/draw_star.yaml")
    run.result["best_cost"], run.evaluations["cost"], run.html

The host is C++ (the `_mops` extension beside this file); `run` works in this process with the GIL
released, and Ctrl-C stops it cleanly (its record is kept; KeyboardInterrupt is raised after).
`sweep`, `report` and `program_run` call the `mops` executable installed beside the library, as
the command line does: a sweep is one process per run anyway. See docs/python.md.
"""

import csv
import json
import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

from . import _mops

__version__ = _mops.__version__
Error = _mops.Error  # a run that cannot start, a plugin that cannot load (a RuntimeError)

__all__ = ["ConfigError", "Error", "Run", "Sweep", "plugins", "describe", "validate", "run", "open_run", "sweep",
           "report", "program_run", "executable"]


class ConfigError(Error):
    """A bad configuration: every problem found, each with its file, line and column.

    `file`, `line`, `column` and `problem` are those of the first; `diagnostics` lists all of them as
    dicts (file, line, column, message, text)."""

    def __init__(self, message, diagnostics=()):
        super().__init__(message)
        self.diagnostics = list(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else {}
        self.file = first.get("file")
        self.line = first.get("line")
        self.column = first.get("column")
        self.problem = first.get("message")


def _strings(xs):
    if xs is None:
        return []
    if isinstance(xs, (str, bytes)):
        raise TypeError("give overrides as a list of 'key.path=value' strings, e.g. ['seed=2']")
    if isinstance(xs, dict):
        return ["%s=%s" % (k, json.dumps(v) if not isinstance(v, str) else v) for k, v in xs.items()]
    return [str(x) for x in xs]


def executable():
    """The `mops` command line program of this installation (or build tree)."""
    lib = pathlib.Path(_mops.framework_library())
    exe = lib.parent.parent / "bin" / "mops"
    if not exe.exists():
        raise Error("no mops executable at %s (beside %s)" % (exe, lib))
    return exe


def plugins(kind=None, plugin_dirs=()):
    """Every plugin found: dicts with kind, name, description, environment, library, fingerprint."""
    return _mops.plugins(kind, list(map(str, plugin_dirs)))


def describe(plugin, plugin_dirs=()):
    """One plugin and its option schema, e.g. describe("optimizer/cmaes")["options"]."""
    return _mops.describe(plugin, list(map(str, plugin_dirs)))


def validate(path, overrides=None, plugin_dirs=()):
    """Composes and checks an experiment; returns its name, method, seed, plugins and resolved YAML.
    Raises ConfigError naming file, line and column."""
    return _mops.validate(str(path), _strings(overrides), list(map(str, plugin_dirs)))


class Run:
    """A run directory and what it holds (read lazily from its files)."""

    def __init__(self, directory, outcome=None):
        self.directory = pathlib.Path(directory)
        outcome = outcome or {}
        record = self.record
        self.status = outcome.get("status", record.get("status"))
        self.message = outcome.get("message", record.get("message", ""))
        result = self.result or {}
        self.success = bool(outcome.get("success", result.get("success", False)))
        self.best_cost = result.get("best_cost")

    def __repr__(self):
        return "Run(%r, status=%r, best_cost=%r)" % (str(self.directory), self.status, self.best_cost)

    @property
    def record(self):
        """run.json: plugins with fingerprints, seed, machine, times, status."""
        return json.loads((self.directory / "run.json").read_text())

    @property
    def result(self):
        """result.json as a dict (None when the run wrote none)."""
        path = self.directory / "result.json"
        return json.loads(path.read_text()) if path.exists() else None

    @property
    def evaluations(self):
        """evaluations.csv as a dict of numpy arrays, one per column: numbers as float64 (attempt,
        index, solve_iterations as int64, ok as bool), text as object arrays, `params` as an object
        array of float64 vectors (their length can change between attempts)."""
        path = self.directory / "evaluations.csv"
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        if not rows:
            return {}
        header, rows = rows[0], rows[1:]
        columns = {name: [r[i] if i < len(r) else "" for r in rows] for i, name in enumerate(header)}
        ints = {"attempt", "index", "solve_iterations"}
        texts = {"solve_status", "terms", "error", "stage"}
        out = {}
        for name, values in columns.items():
            if name in ints:
                out[name] = np.array([int(v) if v else -1 for v in values], dtype=np.int64)
            elif name == "ok":
                out[name] = np.array([v == "1" for v in values], dtype=bool)
            elif name == "params":
                out[name] = np.array([np.array([float(x) for x in v.split(";")] if v else [], dtype=np.float64)
                                      for v in values] + [None], dtype=object)[:-1]
            elif name in texts:
                out[name] = np.array(values, dtype=object)
            else:
                out[name] = np.array([float(v) if v not in ("", "-") else np.nan for v in values], dtype=np.float64)
        return out

    @property
    def transcript(self):
        """transcript.jsonl: every LLM exchange, as a list of dicts ([] when the method asks no LLM)."""
        path = self.directory / "transcript.jsonl"
        if not path.exists():
            return []
        return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]

    @property
    def images(self):
        """The run's pictures (the outcome's camera.png, each attempt's fed-back picture, cost plots)."""
        return sorted(self.directory.glob("*.png"))

    @property
    def html(self):
        """run.html: the whole run in one self-contained page."""
        return self.directory / "run.html"

    @property
    def config(self):
        """The resolved config (config.yaml) as text."""
        return (self.directory / "config.yaml").read_text()


def open_run(directory):
    """A Run of an existing run directory."""
    return Run(directory)


def run(config, overrides=None, out=None, progress=True, plugin_dirs=()):
    """Runs one experiment here and returns its Run.

    `config` is an experiment YAML file or a dict of one (written to a temporary file in the working
    directory, so its relative paths and presets resolve as they would for a file there). `overrides`
    are 'key.path=value' strings (or a dict). `out` is the run directory (default
    runs/<name>/<time>_seed<seed>). Ctrl-C stops the run between evaluations: its record is kept and
    KeyboardInterrupt is raised. A run that fails after it started returns with status "failed"."""
    temporary = None
    if isinstance(config, dict):
        import yaml  # python3-yaml
        fd, temporary = tempfile.mkstemp(prefix=".mops-", suffix=".yaml", dir=os.getcwd())
        with os.fdopen(fd, "w") as f:
            yaml.safe_dump(config, f, sort_keys=False)
        path = temporary
    else:
        path = str(config)
    command_line = "python: mops.run(%r%s)" % (path if temporary is None else "<dict>",
                                               ", overrides=%r" % _strings(overrides) if overrides else "")
    try:
        outcome = _mops.run(path, _strings(overrides), "" if out is None else str(out), bool(progress),
                            list(map(str, plugin_dirs)), command_line)
    finally:
        if temporary is not None:
            os.unlink(temporary)
    r = Run(outcome["directory"], outcome)
    if outcome["interrupted"]:
        raise KeyboardInterrupt("the run was stopped; its record: %s" % r.directory)
    return r


class Sweep:
    """A sweep directory: its manifest, its runs and (once reported) its report."""

    def __init__(self, directory):
        self.directory = pathlib.Path(directory)

    def __repr__(self):
        return "Sweep(%r)" % str(self.directory)

    @property
    def manifest(self):
        return json.loads((self.directory / "sweep.json").read_text())

    @property
    def runs(self):
        """The runs that have a record, in the sweep's order."""
        return [Run(self.directory / r["dir"]) for r in self.manifest["runs"]
                if (self.directory / r["dir"] / "run.json").exists()]

    @property
    def html(self):
        return self.directory / "report.html"


def _call(args, check=True):
    r = subprocess.run([str(executable())] + [str(a) for a in args], capture_output=True, text=True)
    if check and r.returncode != 0:
        if r.returncode == 2:
            raise ConfigError(r.stderr.strip(), [])
        raise Error("mops %s failed (exit %d): %s" % (args[0], r.returncode, r.stderr.strip()[-4000:]))
    return r


def sweep(path, overrides=None, jobs=2, out=None, write_report=True):
    """Runs every run of a sweep file (one `mops run` process each, `jobs` at once) and, unless
    write_report=False, writes its report; returns the Sweep. Re-running resumes (completed runs are kept)."""
    args = ["sweep", str(path)] + _strings(overrides) + ["--jobs", str(int(jobs))]
    if out is not None:
        args += ["--out", str(out)]
    r = _call(args)
    s = Sweep(r.stdout.strip().splitlines()[-1])
    if write_report:
        report(s.directory)
    return s


def report(directory):
    """Writes report.md, report.csv, figures/ and report.html of a sweep directory; returns the
    report as a dict: `groups` (rows of report.csv), `html`, `markdown` and `missing` (True when a
    run is missing or failed)."""
    directory = pathlib.Path(directory)
    r = _call(["report", str(directory)], check=False)
    if r.returncode not in (0, 1):
        raise Error("mops report failed (exit %d): %s" % (r.returncode, r.stderr.strip()[-4000:]))
    with open(directory / "report.csv", newline="") as f:
        groups = list(csv.DictReader(f))
    return {"groups": groups, "html": directory / "report.html", "markdown": directory / "report.md",
            "missing": r.returncode == 1}


def program_run(program, environment=None, task=None, params=None, simulator=None, solver=None, parameters=None,
                options=None, config=None, overrides=None):
    """Runs one LLM program the way `mops program run` does (plans it, and with a task executes
    and scores the plan) and returns a dict: `cost`, `terms`, `error`, `outcome` (the environment's,
    e.g. strokes), `solve_s`, `simulate_s`, ... as `--json` writes them, plus `output` (what the
    command printed: parameters, plan) and `exit_code`. `program` is a .py file or a reply's text;
    `params` the flat vector or the program's own structure; `options` a dict of
    {"environment"|"task"|"solver"|"simulator": {...}}. Or `config`, an experiment file whose
    environment, task, solver and simulator are used, with `overrides` as `run` takes them (e.g.
    ["environment=draw_commanded"]). Without a task, only `output` and `exit_code`."""
    with tempfile.TemporaryDirectory(prefix="mops-program-") as tmp:
        if not os.path.exists(str(program)):
            path = os.path.join(tmp, "program.py")
            with open(path, "w") as f:
                f.write(program)
            program = path
        out = os.path.join(tmp, "out.json")
        args = ["program", "run", "--program", program, "--json", out]
        if config is not None:
            args += ["--config", str(config)] + _strings(overrides)
        elif environment is not None:
            args += ["--environment", environment]
        for flag, value in (("--task", task), ("--simulator", simulator), ("--solver", solver),
                            ("--parameters", parameters)):
            if value is not None:
                args += [flag, value]
        if params is not None:
            args += ["--params", json.dumps(params if not isinstance(params, np.ndarray) else params.tolist())]
        for kind, value in (options or {}).items():
            args += ["--%s-options" % kind, json.dumps(value)]
        r = _call(args, check=False)
        if r.returncode == 2 or ((task is not None or config is not None) and not os.path.exists(out)):
            raise Error("mops program run failed (exit %d): %s" % (r.returncode, r.stderr.strip()[-4000:]))
        result = {}
        if os.path.exists(out):
            with open(out) as f:
                result = json.load(f)
        result["output"] = r.stdout + r.stderr
        result["exit_code"] = r.returncode
        return result
