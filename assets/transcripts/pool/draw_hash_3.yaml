# Replay pool for Fig. 6 (configs/paper/feedback_draw.yaml), draw_hash, seed 3: written for mops,
# not recorded. The first program raises (an offset index one too far: IndexError on the last line);
# the feedback names the line and the second reply fixes it.
replies:
- |
  The figure with one offset per point for the optimiser.
  ```python
  def gen_plan(state, center, size, offsets):
      cx, cy = center
      s = size / 2
      t = size / 6
      lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
               (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
      return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
              for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, [offsets[i + 1] for i in range(len(lines))])]

  def gen_initial_guess(initial):
      return {"center": [0.32, 0.24], "size": 0.24, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(4)]}
  ```
- |
  The offsets were read one place too far along; each point now uses its own.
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
