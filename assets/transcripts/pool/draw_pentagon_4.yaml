# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_pentagon, seed 4: written for
# mops, not recorded. Two flaws in a row: the first reply has no code at all, the second is the
# first reply of draw_pentagon_mops.yaml (its flaw), only the third is right: one feedback round is
# not enough.
replies:
- |
  I would draw the figure with straight lines between its corner points, centred on the board, and let the optimiser adjust each point.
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
