# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_pentagon, seed 3: written for
# mops, not recorded. The first program raises (an offset index one too far: IndexError on the last
# line); the feedback names the line and the second reply fixes it.
replies:
- |
  The figure with one offset per point for the optimiser.
  ```python
  def gen_plan(state, center, radius, offsets):
      import math
      cx, cy = center
      corners = []
      for k in range(5):
          angle = math.pi / 2 + k * 2 * math.pi / 5
          dx, dy = offsets[k + 1]
          corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
      return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "radius": 0.15, "offsets": [[0.0, 0.0] for _ in range(5)]}
  ```
- |
  The offsets were read one place too far along; each point now uses its own.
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
