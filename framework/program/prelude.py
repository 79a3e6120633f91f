# The Python side of the program sandbox: the API the LLM's programs see (Action, Frame, the state
# class, samplers), the restricted namespace they run in, parameter flattening, and the request
# loop. It runs in a separate worker process, after which the worker locks itself down with
# resource limits and a seccomp filter (mops-program-worker.cpp): this file is the convenience
# layer that turns mistakes into clear messages, not the security boundary.
import builtins as _builtins
import inspect as _inspect
import json as _json
import math
import os as _os
import random as _random
import signal as _signal
import struct as _struct
import sys as _sys
import traceback as _traceback

import numpy
import numpy as np

# Modules a program may import (all imported here, before the worker is locked down).
import cmath, collections, copy, dataclasses, functools, heapq, itertools, operator, statistics, bisect, typing, fractions, string  # noqa: E401,F401

ALLOWED_MODULES = ("math", "cmath", "numpy", "random", "itertools", "functools", "collections", "typing",
                   "dataclasses", "copy", "statistics", "operator", "heapq", "bisect", "fractions", "string")
PROGRAM_FILE = "<program>"
_REQUEST_FD = _REPLY_FD = 3  # one socket, both directions


class _CpuLimit(BaseException):
    """Raised in the program when its CPU time runs out (a BaseException: `except Exception` keeps it)."""


def _on_cpu_limit(signum, frame):
    raise _CpuLimit()


# ---------------------------------------------------------------------------------------------
# The API of the reference release.

class Action:
    """Action(name, params): one skill call of a plan: a skill of the environment and its parameters."""

    def __init__(self, name, params=None):
        self.name = name
        self.params = [] if params is None else params

    def __repr__(self):
        return f"Action({self.name!r}, {self.params!r})"

    def __eq__(self, other):
        return isinstance(other, Action) and self.name == other.name and self.params == other.params


class Frame:
    """A body of the scene as the program sees it (the reference's fields)."""

    def __init__(self, name="", x_pos=0.0, y_pos=0.0, z_pos=0.0, x_rot=0.0, y_rot=0.0, z_rot=0.0, size=None,
                 color=None):
        self.name = name
        self.x_pos, self.y_pos, self.z_pos = x_pos, y_pos, z_pos
        self.x_rot, self.y_rot, self.z_rot = x_rot, y_rot, z_rot
        self.size = [] if size is None else size
        self.color = [] if color is None else color

    def __repr__(self):
        return (f"Frame(name={self.name!r}, x_pos={self.x_pos}, y_pos={self.y_pos}, z_pos={self.z_pos}, "
                f"x_rot={self.x_rot}, y_rot={self.y_rot}, z_rot={self.z_rot}, size={self.size}, color={self.color})")


class State:
    """The environment's state: `frames` and `getFrame(name)`."""

    def __init__(self, frames=None):
        self.frames = [] if frames is None else frames

    def getFrame(self, name):
        for f in self.frames:
            if f.name == name:
                return f
        raise ValueError(f"getFrame: there is no frame named {name!r}; frames: {[f.name for f in self.frames]}")

    def __repr__(self):
        return f"{type(self).__name__}(frames={self.frames!r})"


class ContinuousSampler:
    """PRoC3S: a value uniform in [min, max], or an array of that shape."""

    def __init__(self, min, max, shape=None):  # noqa: A002 - the reference's parameter names
        self.min, self.max, self.shape = min, max, shape

    def sample(self):
        if self.shape is None:
            return _random.uniform(self.min, self.max)
        return numpy.random.uniform(self.min, self.max, self.shape).tolist()


class DiscreteSampler:
    """PRoC3S: one of `values`."""

    def __init__(self, values):
        self.values = list(values)

    def sample(self):
        return _random.choice(self.values)


# ---------------------------------------------------------------------------------------------
# The namespace programs run in.

_real_import = _builtins.__import__


def _guarded_import(name, globals=None, locals=None, fromlist=(), level=0):
    if level != 0:
        raise ImportError("relative imports are not available to programs")
    root = name.split(".")[0]
    if root not in ALLOWED_MODULES:
        raise ImportError(f"import of module '{name}' is not allowed; programs may import: {', '.join(ALLOWED_MODULES)}")
    return _real_import(name, globals, locals, fromlist, level)


_REMOVED_BUILTINS = ("open", "eval", "exec", "compile", "input", "breakpoint", "exit", "quit", "help", "globals",
                     "locals", "vars", "memoryview", "__loader__", "__spec__", "__build_class__")
_safe_builtins = {k: v for k, v in vars(_builtins).items() if k not in _REMOVED_BUILTINS}
_safe_builtins["__import__"] = _guarded_import
_safe_builtins["__build_class__"] = _builtins.__build_class__  # class statements need it


class _CappedWriter:
    """sys.stdout/stderr of a program: keeps the first `cap` characters."""

    def __init__(self, cap):
        self.cap, self.parts, self.size, self.truncated = cap, [], 0, False

    def write(self, text):
        text = str(text)
        room = self.cap - self.size
        if room > 0:
            self.parts.append(text[:room])
            self.size += min(room, len(text))
        if len(text) > max(room, 0):
            self.truncated = True
        return len(text)

    def flush(self):
        pass

    def text(self):
        return "".join(self.parts)


class _ProgramError(Exception):
    def __init__(self, kind, message, line=0):
        super().__init__(message)
        self.kind, self.message, self.line = kind, message, line


class _Session:
    def __init__(self):
        self.ns = None
        self.lines = []
        self.skills = []
        self.state = None
        self.tree = None  # how gen_initial_guess's dict / gen_domain's samplers flatten
        self.limits = {"cpu_seconds": 2.0, "output_bytes": 65536}
        self.output = None

    # -- helpers ------------------------------------------------------------------------------
    def _line_text(self, line):
        return self.lines[line - 1].strip() if 0 < line <= len(self.lines) else ""

    def _where(self, tb):
        frames = [f for f in _traceback.extract_tb(tb) if f.filename == PROGRAM_FILE]
        if not frames:
            return 0, ""
        path = " <- ".join(f"line {f.lineno} in {f.name}" for f in reversed(frames))
        return frames[-1].lineno, path

    def _run(self, what, fn, *args, **kwargs):
        """Calls program code under the CPU limit, turning every failure into a _ProgramError."""
        output = self.output = _CappedWriter(int(self.limits["output_bytes"]))
        _sys.stdout = _sys.stderr = output
        cpu = float(self.limits["cpu_seconds"])
        try:
            _signal.setitimer(_signal.ITIMER_PROF, cpu, 0.05)
            try:
                return fn(*args, **kwargs)
            finally:
                _signal.setitimer(_signal.ITIMER_PROF, 0, 0)  # disarmed before any handler below runs
        except _CpuLimit as e:
            line, path = self._where(e.__traceback__)
            raise _ProgramError("cpu_limit", f"{what} was stopped after {cpu:g} s of CPU time (the limit)"
                                + (f", at program line {line}: `{self._line_text(line)}` ({path})" if line else ""),
                                line)
        except MemoryError as e:
            line, path = self._where(e.__traceback__)
            raise _ProgramError("memory_limit", f"{what} ran out of memory (limit {self.limits.get('memory_mb')} MiB)"
                                + (f" at program line {line}: `{self._line_text(line)}`" if line else ""), line)
        except RecursionError as e:
            line, path = self._where(e.__traceback__)
            raise _ProgramError("exception", f"{what} raised RecursionError: {e}"
                                + (f" at program line {line}: `{self._line_text(line)}`" if line else ""), line)
        except SystemExit as e:
            line, _ = self._where(e.__traceback__)
            raise _ProgramError("exception", f"{what} tried to exit the interpreter (SystemExit {e.code!r}); "
                                "a program must return its result instead", line)
        except BaseException as e:  # noqa: B902 - everything a program throws is reported
            line, path = self._where(e.__traceback__)
            message = f"{what} raised {type(e).__name__}: {e}"
            if line:
                message += f" at program line {line}: `{self._line_text(line)}`"
                if " <- " in path:
                    message += f" (call chain: {path})"
            raise _ProgramError("exception", message, line)
        finally:
            _sys.stdout, _sys.stderr = _sys.__stdout__, _sys.__stderr__

    def _function(self, name):
        fn = self.ns.get(name)
        if not callable(fn):
            defined = sorted(k for k, v in self.ns.items() if callable(v) and getattr(v, "__module__", "") == "program")
            raise _ProgramError("missing_function", f"the program defines no function {name}()"
                                + (f" (it defines: {', '.join(defined)})" if defined else ""))
        return fn

    # -- operations ---------------------------------------------------------------------------
    def load(self, req):
        self.limits.update(req.get("limits", {}))
        self.skills = list(req.get("skills", []))
        state = req.get("state", {})
        cls = type(str(state.get("class", "State")), (State,), {})
        self.state = cls([Frame(**f) for f in state.get("frames", [])])
        code = req["code"]
        self.lines = code.splitlines()
        # Both domains' state names resolve (a type annotation of the other one must not break a
        # program); the environment's own class is what the functions receive.
        ns = {"__builtins__": _safe_builtins, "__name__": "program", "Action": Action, "Frame": Frame,
              "State": State, "DrawState": cls, "PushState": cls, cls.__name__: cls, "math": math,
              "np": numpy, "numpy": numpy, "random": _random, "ContinuousSampler": ContinuousSampler,
              "DiscreteSampler": DiscreteSampler}
        try:
            compiled = _builtins.compile(code, PROGRAM_FILE, "exec")
        except SyntaxError as e:
            text = (e.text or "").rstrip("\n")
            caret = (" " * (max(e.offset or 1, 1) - 1 + 4) + "^") if text else ""
            raise _ProgramError("syntax", f"SyntaxError at program line {e.lineno}, column {e.offset}: {e.msg}"
                                + (f"\n    {text.strip()}" if text else ""), e.lineno or 0)
        self.ns = ns
        self._run("the program's top level", _builtins.exec, compiled, ns)
        functions = sorted(k for k, v in ns.items() if callable(v) and getattr(v, "__module__", "") == "program")
        return {"functions": functions, "output": self.output.text()}

    def initial_guess(self, req):
        fn = self._function("gen_initial_guess")
        guess = self._run("gen_initial_guess", fn, self.state)
        if not isinstance(guess, dict):
            raise _ProgramError("bad_return", f"gen_initial_guess must return a dict of initial values, it returned "
                                f"{type(guess).__name__}: {_short(guess)}")
        flat, names = [], []
        tree = {"t": "dict", "keys": [str(k) for k in guess.keys()],
                "items": [_flatten(v, str(k), flat, names) for k, v in guess.items()]}
        for x, n in zip(flat, names):
            if not math.isfinite(x):
                raise _ProgramError("bad_return", f"gen_initial_guess: initial value {n} is {x}")
        plan = self._function("gen_plan")
        try:
            _inspect.signature(plan).bind(self.state, *[None] * len(guess))
        except TypeError:
            params = list(_inspect.signature(plan).parameters)
            raise _ProgramError("bad_arity", f"gen_plan({', '.join(params)}) cannot take the state plus the "
                                f"{len(guess)} values of gen_initial_guess ({', '.join(map(str, guess.keys()))}): "
                                f"the values are passed by position, in the dict's order; give gen_plan one "
                                f"parameter per value", plan.__code__.co_firstlineno)
        self._set_tree(tree)
        return {"tree": tree, "x0": flat, "names": names}

    def domain(self, req):
        fn = self._function("gen_domain")
        dom = self._run("gen_domain", fn, self.state)
        if not isinstance(dom, dict):
            raise _ProgramError("bad_return", f"gen_domain must return a dict of samplers, it returned "
                                f"{type(dom).__name__}")
        entries, lower, upper, names = [], [], [], []
        for key, s in dom.items():
            if isinstance(s, ContinuousSampler):
                lo, hi = float(s.min), float(s.max)
                if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                    raise _ProgramError("bad_return", f"gen_domain: {key} has an empty or infinite range [{lo}, {hi}]")
                shape = [] if s.shape is None else ([int(s.shape)] if isinstance(s.shape, int) else [int(d) for d in s.shape])
                count = int(numpy.prod(shape)) if shape else 1
                entries.append({"key": str(key), "kind": "continuous", "shape": shape})
                lower += [lo] * count
                upper += [hi] * count
                names += [f"{key}{_index_suffix(i, shape)}" for i in range(count)]
            elif isinstance(s, DiscreteSampler):
                if not s.values:
                    raise _ProgramError("bad_return", f"gen_domain: {key} is a DiscreteSampler without values")
                entries.append({"key": str(key), "kind": "discrete", "values": [_jsonable(v) for v in s.values]})
                lower.append(0.0)
                upper.append(float(len(s.values)))
                names.append(str(key))
            else:
                raise _ProgramError("bad_return", f"gen_domain: {key} must be a ContinuousSampler or DiscreteSampler, "
                                    f"it is {type(s).__name__}")
        plan = self._function("gen_plan")
        try:
            _inspect.signature(plan).bind(self.state, **{e["key"]: None for e in entries})
        except TypeError as e:
            raise _ProgramError("bad_arity", f"gen_plan{_inspect.signature(plan)} cannot take the samples of gen_domain "
                                f"({', '.join(e2['key'] for e2 in entries)}) by keyword: {e}",
                                plan.__code__.co_firstlineno)
        self._set_tree({"t": "domain", "entries": entries})
        return {"tree": self.tree, "lower": lower, "upper": upper, "names": names}

    def template(self, req):
        self._set_tree(req["tree"])
        return {}

    def _set_tree(self, tree):
        """Keeps the structure and compiles the vector -> arguments mapping once (plan runs it per call)."""
        self.tree = tree
        counter = [0]

        def leaf():
            counter[0] += 1
            return f"x[{counter[0] - 1}]"

        def build(t):
            kind = t["t"]
            if kind == "num":
                return leaf()
            if kind == "fixed":
                return repr(t["v"])
            if kind == "array":
                count = int(numpy.prod(t["shape"])) if t["shape"] else 1
                return f"_np.array([{', '.join(leaf() for _ in range(count))}]).reshape({tuple(t['shape'])!r})"
            if kind in ("list", "tuple"):
                inner = ", ".join(build(i) for i in t["items"])
                return f"[{inner}]" if kind == "list" else f"({inner}{',' if len(t['items']) == 1 else ''})"
            return "{" + ", ".join(f"{k!r}: {build(i)}" for k, i in zip(t["keys"], t["items"])) + "}"

        if tree["t"] == "domain":
            parts = []
            for e in tree["entries"]:
                if e["kind"] == "discrete":
                    parts.append(f"{e['key']!r}: _pick({e['values']!r}, {leaf()})")
                elif e["shape"]:
                    count = int(numpy.prod(e["shape"]))
                    parts.append(f"{e['key']!r}: _np.array([{', '.join(leaf() for _ in range(count))}])"
                                 f".reshape({tuple(e['shape'])!r}).tolist()")
                else:
                    parts.append(f"{e['key']!r}: {leaf()}")
            positional = "lambda x: ()"
            keywords = "lambda x: {" + ", ".join(parts) + "}"
        else:
            values = [build(i) for i in tree["items"]]
            positional = "lambda x: (" + "".join(v + ", " for v in values) + ")"
            keywords = "lambda x: {" + ", ".join(f"{k!r}: {v}" for k, v in zip(tree["keys"], values)) + "}"
        scope = {"_np": numpy, "_pick": _pick}
        self.positional = eval(compile(positional, "<parameters>", "eval"), scope)
        self.keywords = eval(compile(keywords, "<parameters>", "eval"), scope)
        self.dimension = counter[0]

    def plan(self, passing, x):
        fn = self._function("gen_plan")
        if passing == "none":
            result = self._run("gen_plan", fn, self.state)
        else:
            if self.tree is None:
                raise _ProgramError("protocol", "plan before initial_guess/domain")
            if len(x) != self.dimension:
                raise _ProgramError("protocol", f"plan got {len(x)} values for {self.dimension} parameters")
            if self.tree["t"] == "domain" or passing == "keyword":
                result = self._run("gen_plan", fn, self.state, **self.keywords(x))
            else:
                result = self._run("gen_plan", fn, self.state, *self.positional(x))
        return _encode_plan(self._actions(result), self.output.text(), self.output.truncated)

    def _actions(self, result):
        if isinstance(result, Action):
            result = [result]
        if not isinstance(result, (list, tuple)):
            raise _ProgramError("bad_return", f"gen_plan must return a list of Action, it returned "
                                f"{type(result).__name__}: {_short(result)}")
        out = []
        for i, a in enumerate(result):
            if type(a) is not Action and not isinstance(a, Action):
                raise _ProgramError("bad_return", f"gen_plan: item {i} of the plan is {type(a).__name__} "
                                    f"({_short(a)}), not an Action")
            if not isinstance(a.name, str):
                raise _ProgramError("bad_return", f"gen_plan: action {i} has a name of type {type(a.name).__name__}")
            if self.skills and a.name not in self.skills:
                raise _ProgramError("unknown_action", f"action {i} is '{a.name}', which is not a skill of this "
                                    f"environment (skills: {', '.join(self.skills)})")
            if type(a.params) is list and all(type(p) is float for p in a.params) and all(map(math.isfinite, a.params)):
                out.append((a.name, a.params, True))  # the common case: a list of finite floats
                continue
            if not isinstance(a.params, (list, tuple, numpy.ndarray)):
                raise _ProgramError("bad_return", f"action {i} ('{a.name}'): params must be a list, got "
                                    f"{type(a.params).__name__}")
            params = []
            for j, p in enumerate(list(a.params)):
                if p is None or isinstance(p, (bool, str)):
                    params.append(p)
                elif isinstance(p, (int, float, numpy.integer, numpy.floating)):
                    v = float(p)
                    if not math.isfinite(v):
                        raise _ProgramError("bad_return", f"action {i} ('{a.name}') parameter {j} is {v}")
                    params.append(v)
                else:
                    raise _ProgramError("bad_return", f"action {i} ('{a.name}') parameter {j} is a "
                                        f"{type(p).__name__} ({_short(p)}); parameters are numbers, strings, "
                                        f"booleans or None")
            out.append((a.name, params, False))
        return out


def _short(v, n=80):
    text = repr(v)
    return text if len(text) <= n else text[:n] + "..."


def _jsonable(v):
    if isinstance(v, (numpy.integer, numpy.floating)):
        return float(v)
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    raise _ProgramError("bad_return", f"value {_short(v)} of type {type(v).__name__} cannot be passed back")


def _index_suffix(i, shape):
    if not shape:
        return ""
    idx = numpy.unravel_index(i, shape)
    return "".join(f"[{int(k)}]" for k in idx)


def _flatten(value, name, flat, names):
    """Expands numbers (optimised), lists, tuples, arrays and dicts; keeps bools, strings, None fixed."""
    if isinstance(value, (bool, numpy.bool_)) or value is None or isinstance(value, str):
        return {"t": "fixed", "v": _jsonable(value if not isinstance(value, numpy.bool_) else bool(value))}
    if isinstance(value, (int, float, numpy.integer, numpy.floating)):
        flat.append(float(value))
        names.append(name)
        return {"t": "num"}
    if isinstance(value, numpy.ndarray):
        if value.dtype.kind not in "iuf":
            raise _ProgramError("bad_return", f"initial value {name} is an array of {value.dtype}, not of numbers")
        for i, v in enumerate(value.ravel()):
            flat.append(float(v))
            names.append(f"{name}{_index_suffix(i, list(value.shape))}")
        return {"t": "array", "shape": list(value.shape)}
    if isinstance(value, (list, tuple)):
        return {"t": "list" if isinstance(value, list) else "tuple",
                "items": [_flatten(v, f"{name}[{i}]", flat, names) for i, v in enumerate(value)]}
    if isinstance(value, dict):
        return {"t": "dict", "keys": [str(k) for k in value],
                "items": [_flatten(v, f"{name}.{k}", flat, names) for k, v in value.items()]}
    raise _ProgramError("bad_return", f"initial value {name} is a {type(value).__name__} ({_short(value)}); "
                        "initial values are numbers or lists, tuples, arrays or dicts of them")


_PASSING = {b"p": "positional", b"k": "keyword", b"n": "none"}


def _pick(values, v):
    return values[min(max(int(math.floor(v)), 0), len(values) - 1)]


def _unflatten(tree, x):
    t = tree["t"]
    if t == "num":
        return next(x)
    if t == "fixed":
        return tree["v"]
    if t == "array":
        count = int(numpy.prod(tree["shape"])) if tree["shape"] else 1
        return numpy.array([next(x) for _ in range(count)]).reshape(tree["shape"])
    if t == "list":
        return [_unflatten(i, x) for i in tree["items"]]
    if t == "tuple":
        return tuple(_unflatten(i, x) for i in tree["items"])
    return {k: _unflatten(i, x) for k, i in zip(tree["keys"], tree["items"])}


# ---------------------------------------------------------------------------------------------
# The request loop: 4-byte little-endian length, then a JSON object, in both directions.

def _read_exact(n):
    chunks, got = [], 0
    while got < n:
        chunk = _os.read(_REQUEST_FD, n - got)
        if not chunk:
            return None
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def _encode_plan(actions, output, truncated):
    """A plan reply, binary (the hot path): b"A", the action count, then per action its name and its
    parameters — b"F" + doubles when all are numbers, else b"M" + one tagged value each — and the
    captured output."""
    parts = [b"A", _struct.pack("<I", len(actions))]
    for name, params, all_float in actions:
        encoded = name.encode()
        parts.append(_struct.pack("<HH", len(encoded), len(params)))
        parts.append(encoded)
        if all_float:
            parts.append(b"F" + _struct.pack(f"<{len(params)}d", *params))
            continue
        parts.append(b"M")
        for p in params:
            if p is None:
                parts.append(b"n")
            elif isinstance(p, bool):
                parts.append(b"b" + bytes([p]))
            elif isinstance(p, str):
                text = p.encode()
                parts.append(b"s" + _struct.pack("<I", len(text)) + text)
            else:
                parts.append(b"f" + _struct.pack("<d", p))
    text = output.encode()
    parts.append(_struct.pack("<IB", len(text), bool(truncated)))
    parts.append(text)
    return b"".join(parts)


def _send(obj):
    _send_bytes(_json.dumps(obj, separators=(",", ":")).encode())


def _send_bytes(data):
    msg = _struct.pack("<I", len(data)) + data
    view = memoryview(msg)
    while view:
        n = _os.write(_REPLY_FD, view)
        view = view[n:]


def serve():
    session = _Session()
    ops = {"load": session.load, "initial_guess": session.initial_guess, "domain": session.domain,
           "template": session.template}
    while True:
        header = _read_exact(4)
        if header is None:
            return
        body = _read_exact(_struct.unpack("<I", header)[0])
        if body is None:
            return
        try:
            if body[:1] == b"P":
                passing = _PASSING[body[1:2]]
                x = list(_struct.unpack_from(f"<{(len(body) - 2) // 8}d", body, 2))
                _send_bytes(session.plan(passing, x))
                continue
            req = _json.loads(body)
            op = ops.get(req.get("op"))
            if op is None:
                raise _ProgramError("protocol", f"unknown operation {req.get('op')!r}")
            reply = op(req)
            reply["ok"] = True
        except _ProgramError as e:
            reply = {"ok": False, "kind": e.kind, "message": e.message, "line": e.line}
        except BaseException as e:  # noqa: B902 - a broken request must not end the worker
            reply = {"ok": False, "kind": "protocol", "message": f"{type(e).__name__}: {e}", "line": 0}
        _send(reply)


_signal.signal(_signal.SIGPROF, _on_cpu_limit)
