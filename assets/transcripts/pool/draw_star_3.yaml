# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_star, seed 3: written for mops,
# not recorded. The first program raises (an offset index one too far: IndexError on the last line);
# the feedback names the line and the second reply fixes it.
replies:
- |
  The figure with one offset per point for the optimiser.
  ```python
  def gen_plan(state, center, outer_radius, inner_ratio, offsets):
      import math
      cx, cy = center
      points = []
      for k in range(10):
          angle = math.pi / 2 + k * math.pi / 5
          r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
          dx, dy = offsets[k + 1]
          points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
      return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "outer_radius": 0.18, "inner_ratio": 0.5,
              "offsets": [[0.0, 0.0] for _ in range(10)]}
  ```
- |
  The offsets were read one place too far along; each point now uses its own.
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
