# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_star, seed 1: written for mops,
# not recorded. Right the first time: the first reply is already the corrected program of
# draw_star_mops.yaml; the follow-ups keep it.
replies:
- |
  Here is the program; the offsets let the optimiser correct every point.
  ```python
  def gen_plan(state, center, outer_radius, inner_ratio, offsets):
      import math
      cx, cy = center
      points = []
      for k in range(10):
          angle = math.pi / 2 + k * math.pi / 5
          r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
          dx, dy = offsets[k]
          points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
      return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "outer_radius": 0.18, "inner_ratio": 0.5,
              "offsets": [[0.0, 0.0] for _ in range(10)]}
  ```
- |
  The star keeps its ten lines; the optimiser continues from the same structure.
  ```python
  def gen_plan(state, center, outer_radius, inner_ratio, offsets):
      import math
      cx, cy = center
      points = []
      for k in range(10):
          angle = math.pi / 2 + k * math.pi / 5
          r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
          dx, dy = offsets[k]
          points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
      return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.25], "outer_radius": 0.2, "inner_ratio": 0.5,
              "offsets": [[0.0, 0.0] for _ in range(10)]}
  ```
- |
  The star keeps its ten lines; the optimiser continues from the same structure.
  ```python
  def gen_plan(state, center, outer_radius, inner_ratio, offsets):
      import math
      cx, cy = center
      points = []
      for k in range(10):
          angle = math.pi / 2 + k * math.pi / 5
          r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
          dx, dy = offsets[k]
          points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
      return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.25], "outer_radius": 0.2, "inner_ratio": 0.5,
              "offsets": [[0.0, 0.0] for _ in range(10)]}
  ```
