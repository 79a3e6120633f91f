# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_star, seed 2: written for mops,
# not recorded. As draw_star_mops.yaml: its first reply's flaw, then the fix.
replies:
- |
  A five-pointed star can be drawn by connecting every second corner of a regular pentagon.
  ```python
  def gen_plan(state, center, radius, offsets):
      import math
      cx, cy = center
      corners = []
      for k in range(5):
          angle = math.pi / 2 + k * 2 * math.pi / 5
          dx, dy = offsets[k]
          corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
      order = [0, 2, 4, 1, 3]
      return [Action("draw_line", [*corners[order[k]], *corners[order[(k + 1) % 5]]]) for k in range(5)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "radius": 0.18, "offsets": [[0.0, 0.0] for _ in range(5)]}
  ```
- |
  The star must not cross itself: it needs ten lines that alternate between five outer and five
  inner points. Every point keeps its own offset for the optimiser.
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
