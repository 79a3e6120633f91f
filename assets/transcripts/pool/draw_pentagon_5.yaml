# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_pentagon, seed 5: written for
# mops, not recorded. The first program is right but starts at the board's right edge (centre x 0.6
# of 0.64 m), so the figure leaves the board; the feedback shows it and the second reply recentres
# it.
replies:
- |
  The figure placed towards the right of the board.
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
      return {"center": [0.6, 0.24], "radius": 0.15, "offsets": [[0.0, 0.0] for _ in range(5)]}
  ```
- |
  The figure left the board; it is centred on the board now.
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
