# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_star, seed 5: written for mops,
# not recorded. The first program is right but starts at the board's right edge (centre x 0.6 of
# 0.64 m), so the figure leaves the board; the feedback shows it and the second reply recentres it.
replies:
- |
  The figure placed towards the right of the board.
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
      return {"center": [0.6, 0.24], "outer_radius": 0.18, "inner_ratio": 0.5,
              "offsets": [[0.0, 0.0] for _ in range(10)]}
  ```
- |
  The figure left the board; it is centred on the board now.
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
