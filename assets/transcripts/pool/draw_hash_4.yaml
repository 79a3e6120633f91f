# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_hash, seed 4: written for mops,
# not recorded. Two flaws in a row: the first reply has no code at all, the second is the first
# reply of draw_hash_mops.yaml (its flaw), only the third is right: one feedback round is not
# enough.
replies:
- |
  I would draw the figure with straight lines between its corner points, centred on the board, and let the optimiser adjust each point.
- |
  Two vertical and two horizontal lines that cross at a third and two thirds of their length.
  ```python
  def gen_plan(state, center, size, offsets):
      cx, cy = center
      s = size / 2
      t = size / 6
      lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
               (cx - s, cy - t, cx + s, cy - t)]
      return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
              for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "size": 0.24, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(4)]}
  ```
- |
  A # has two horizontal lines; the second one was missing.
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
