"""An equilateral triangle on the whiteboard: examples/triangle/triangle.cpp, written in Python.

A task file for the `python` task plugin (task: {plugin: python, options: {file: triangle.py,
environment: draw}}). It declares GOAL, TARGET and MAX_ERROR and defines cost(outcome), where
`outcome` is the draw environment's outcome: outcome["strokes"] is the list of lines the top camera
saw, in drawing order, each a dict of numpy arrays: "start" and "vector" in camera pixels,
"board_start" and "board_end" in board metres (NaN where a line was infeasible).
"""
import math

import numpy as np

ENVIRONMENT = "draw"
GOAL = "Draw an equilateral triangle on the whiteboard: three straight sides of equal length whose ends meet."
TARGET = 1.0
# The drawing domain's early-exit constants (mops/draw/geometry.hpp).
WRONG_COUNT = 123456789.0
INFEASIBLE = 1e10
SIZE_PENALTY = 700.0
MAX_ERROR = 1500.0  # where the reports' normalised performance reaches 0 (mops::draw::kFigureMaxError)
MIN_SIDE_PX = 40.0


def _angle(a, b):
    return math.acos(min(max(a.dot(b) / (math.sqrt(a.dot(a)) * math.sqrt(b.dot(b)) + 1e-12), -1.0), 1.0))


def cost(outcome):
    strokes = outcome["strokes"]
    if len(strokes) != 3:
        return {"cost": WRONG_COUNT, "note": "expected 3 lines, got %d" % len(strokes)}
    start = np.array([s["start"] for s in strokes])
    vector = np.array([s["vector"] for s in strokes])
    if not (np.isfinite(start).all() and np.isfinite(vector).all()):
        return {"cost": INFEASIBLE, "note": "a line is infeasible or outside the board"}
    connectivity, mean, angles = 0.0, 0.0, 0.0
    lengths = []
    for i in range(3):
        gap = start[i] + vector[i] - start[(i + 1) % 3]
        connectivity += gap.dot(gap)
        lengths.append(math.sqrt(vector[i].dot(vector[i])))
        mean += lengths[i] / 3
        angles += (_angle(-vector[(i + 2) % 3], vector[i]) - math.pi / 3) ** 2
    variance = sum((l - mean) * (l - mean) / 3 for l in lengths)
    terms = {
        "connectivity": 100 * connectivity,
        "side_length": 500 * variance / (mean * mean + 1e-12),
        "interior_angle": 100 * angles,
        "size": SIZE_PENALTY if mean < MIN_SIDE_PX else 0.0,
    }
    total = 0.0
    for value in terms.values():  # summed in the C++ task's order
        total += value
    return total, terms
