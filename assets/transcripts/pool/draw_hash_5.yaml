# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_hash, seed 5: written for mops,
# not recorded. The first program is right but starts at the board's right edge (centre x 0.6 of
# 0.64 m), so the figure leaves the board; the feedback shows it and the second reply recentres it.
replies:
- |
  The figure placed towards the right of the board.
  ```python
  def gen_plan(state, center, size, offsets):
      cx, cy = center
      s = size / 2
      t = size / 6
      lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
               (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
      return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
              for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

  def gen_initial_guess(initial):
      return {"center": [0.6, 0.24], "size": 0.24, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(4)]}
  ```
- |
  The figure left the board; it is centred on the board now.
  ```python
  def gen_plan(state, center, size, offsets):
      cx, cy = center
      s = size / 2
      t = size / 6
      lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
               (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
      return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
              for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "size": 0.24, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(4)]}
  ```
- |
  The same grid; the optimiser refines its lines again.
  ```python
  def gen_plan(state, center, size, offsets):
      cx, cy = center
      s = size / 2
      t = size / 6
      lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
               (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
      return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
              for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.22], "size": 0.22, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(4)]}
  ```
