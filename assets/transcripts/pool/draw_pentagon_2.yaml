# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_pentagon, seed 2: written for
# mops, not recorded. As draw_pentagon_mops.yaml: its first reply's flaw, then the fix.
replies:
- |
  A regular pentagon around the board's centre, large so the camera sees it well.
  ```python
  def gen_plan(state, center, radius, offsets):
      import math
      cx, cy = center
      corners = []
      for k in range(5):
          angle = math.pi / 2 + k * 2 * math.pi / 5
          dx, dy = offsets[k]
          corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
      return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "radius": 0.3, "offsets": [[0.0, 0.0] for _ in range(5)]}
  ```
- |
  The corners left the board: with the board 0.48 m high, the radius must stay well below 0.24 m.
  ```python
  def gen_plan(state, center, radius, offsets):
      import math
      cx, cy = center
      corners = []
      for k in range(5):
          angle = math.pi / 2 + k * 2 * math.pi / 5
          dx, dy = offsets[k]
          corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
      return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "radius": 0.15, "offsets": [[0.0, 0.0] for _ in range(5)]}
  ```
- |
  The same pentagon; the optimiser refines its corners again.
  ```python
  def gen_plan(state, center, radius, offsets):
      import math
      cx, cy = center
      corners = []
      for k in range(5):
          angle = math.pi / 2 + k * 2 * math.pi / 5
          dx, dy = offsets[k]
          corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
      return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.22], "radius": 0.14, "offsets": [[0.0, 0.0] for _ in range(5)]}
  ```
