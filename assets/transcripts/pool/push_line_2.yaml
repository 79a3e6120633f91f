# Replay pool for Fig. 6 (configs/paper/feedback_push.yaml), push_line, seed 2: written for mops,
# not recorded. As push_line_mops.yaml: its first reply's flaw, then the fix.
replies:
- |
  Each block is pushed onto its slot of a line through the blocks' centre, in the order of their
  projections on the line; the optimiser tunes the line's angle, the spacing and every push's ends.
  ```python
  def gen_plan(state, angle, spacing, offsets):
      import numpy as np
      blocks = state.frames[:-1]  # the last frame is the table
      centres = np.array([[b.x_pos, b.y_pos] for b in blocks])
      centre = centres.mean(axis=0)
      direction = np.array([np.cos(angle), np.sin(angle)])
      order = np.argsort(centres @ direction)
      n = len(blocks)
      actions = []
      for rank, i in enumerate(order):
          here = centres[i]
          target = centre + (rank - (n - 1) / 2) * spacing * direction
          move = target - here
          length = np.linalg.norm(move)
          if length < 0.005:
              continue
          u = move / length
          half = max(blocks[i].size[0], blocks[i].size[1]) / 2
          start = here - (half + 0.04) * u + np.array(offsets[rank][:2])
          end = target - (half + 0.015) * u + np.array(offsets[rank][2:])
          actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
      return actions

  def gen_initial_guess(initial):
      n = len(initial.frames[:-1])
      return {"angle": 0.0, "spacing": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(n)]}
  ```
- |
  The state lists only blocks, so every frame must be pushed: block5 was left where it was. Now every
  block gets its slot on the line.
  ```python
  def gen_plan(state, angle, spacing, offsets):
      import numpy as np
      blocks = [f for f in state.frames if f.name.startswith("block")]
      centres = np.array([[b.x_pos, b.y_pos] for b in blocks])
      centre = centres.mean(axis=0)
      direction = np.array([np.cos(angle), np.sin(angle)])
      order = np.argsort(centres @ direction)
      n = len(blocks)
      actions = []
      for rank, i in enumerate(order):
          here = centres[i]
          target = centre + (rank - (n - 1) / 2) * spacing * direction
          move = target - here
          length = np.linalg.norm(move)
          if length < 0.005:
              continue
          u = move / length
          half = max(blocks[i].size[0], blocks[i].size[1]) / 2
          start = here - (half + 0.04) * u + np.array(offsets[rank][:2])
          end = target - (half + 0.015) * u + np.array(offsets[rank][2:])
          actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
      return actions

  def gen_initial_guess(initial):
      n = len([f for f in initial.frames if f.name.startswith("block")])
      return {"angle": 0.0, "spacing": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(n)]}
  ```
- |
  The plan keeps its structure; the optimiser continues from it.
  ```python
  def gen_plan(state, angle, spacing, offsets):
      import numpy as np
      blocks = [f for f in state.frames if f.name.startswith("block")]
      centres = np.array([[b.x_pos, b.y_pos] for b in blocks])
      centre = centres.mean(axis=0)
      direction = np.array([np.cos(angle), np.sin(angle)])
      order = np.argsort(centres @ direction)
      n = len(blocks)
      actions = []
      for rank, i in enumerate(order):
          here = centres[i]
          target = centre + (rank - (n - 1) / 2) * spacing * direction
          move = target - here
          length = np.linalg.norm(move)
          if length < 0.005:
              continue
          u = move / length
          half = max(blocks[i].size[0], blocks[i].size[1]) / 2
          start = here - (half + 0.04) * u + np.array(offsets[rank][:2])
          end = target - (half + 0.015) * u + np.array(offsets[rank][2:])
          actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
      return actions

  def gen_initial_guess(initial):
      n = len([f for f in initial.frames if f.name.startswith("block")])
      return {"angle": 0.0, "spacing": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in range(n)]}
  ```
