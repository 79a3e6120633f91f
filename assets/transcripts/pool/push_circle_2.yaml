# Replay pool for Fig. 6 (configs/paper/feedback_push.yaml), push_circle, seed 2: written for mops,
# not recorded. As push_circle_mops.yaml: its first reply's flaw, then the fix.
replies:
- |
  The blocks go to six evenly spaced slots of a circle, each to the slot in its angular order around
  the centre; the optimiser tunes the centre, the radius, the phase and every push's ends.
  ```python
  def gen_plan(state, center, radius, phase, offsets):
      import numpy as np
      blocks = [f for f in state.frames if f.name.startswith("block")]
      n = len(blocks)
      c = np.array(center)
      angles = [np.arctan2(b.y_pos - c[1], b.x_pos - c[0]) for b in blocks]
      order = np.argsort(angles)
      actions = []
      for slot, i in enumerate(order):
          theta = phase + 2 * np.pi * slot / n
          target = c + radius * np.array([np.cos(theta), np.sin(theta)])
          here = np.array([blocks[i].x_pos, blocks[i].y_pos])
          move = target - here
          length = np.linalg.norm(move)
          if length < 0.005:
              continue
          u = move / length
          half = max(blocks[i].size[0], blocks[i].size[1]) / 2
          start = here - (half + 0.04) * u + np.array(offsets[slot][:2])
          end = target - (half + 0.015) * u + np.array(offsets[slot][2:])
          actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
      return actions

  def gen_initial_guess(initial):
      blocks = [f for f in initial.frames if f.name.startswith("block")]
      cx, cy = 0.0, 0.0  # the centre of the table
      return {"center": [cx, cy], "radius": 0.2, "phase": 0.0, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in blocks]}
  ```
- |
  A circle of radius 0.2 m around (0, 0) passes through the robot's base, so some pushes are
  impossible. The circle is now centred on the blocks themselves.
  ```python
  def gen_plan(state, center, radius, phase, offsets):
      import numpy as np
      blocks = [f for f in state.frames if f.name.startswith("block")]
      n = len(blocks)
      c = np.array(center)
      angles = [np.arctan2(b.y_pos - c[1], b.x_pos - c[0]) for b in blocks]
      order = np.argsort(angles)
      actions = []
      for slot, i in enumerate(order):
          theta = phase + 2 * np.pi * slot / n
          target = c + radius * np.array([np.cos(theta), np.sin(theta)])
          here = np.array([blocks[i].x_pos, blocks[i].y_pos])
          move = target - here
          length = np.linalg.norm(move)
          if length < 0.005:
              continue
          u = move / length
          half = max(blocks[i].size[0], blocks[i].size[1]) / 2
          start = here - (half + 0.04) * u + np.array(offsets[slot][:2])
          end = target - (half + 0.015) * u + np.array(offsets[slot][2:])
          actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
      return actions

  def gen_initial_guess(initial):
      blocks = [f for f in initial.frames if f.name.startswith("block")]
      cx = sum(b.x_pos for b in blocks) / len(blocks)
      cy = sum(b.y_pos for b in blocks) / len(blocks)
      return {"center": [cx, cy], "radius": 0.2, "phase": 0.0, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in blocks]}
  ```
- |
  The plan keeps its structure; the optimiser continues from it.
  ```python
  def gen_plan(state, center, radius, phase, offsets):
      import numpy as np
      blocks = [f for f in state.frames if f.name.startswith("block")]
      n = len(blocks)
      c = np.array(center)
      angles = [np.arctan2(b.y_pos - c[1], b.x_pos - c[0]) for b in blocks]
      order = np.argsort(angles)
      actions = []
      for slot, i in enumerate(order):
          theta = phase + 2 * np.pi * slot / n
          target = c + radius * np.array([np.cos(theta), np.sin(theta)])
          here = np.array([blocks[i].x_pos, blocks[i].y_pos])
          move = target - here
          length = np.linalg.norm(move)
          if length < 0.005:
              continue
          u = move / length
          half = max(blocks[i].size[0], blocks[i].size[1]) / 2
          start = here - (half + 0.04) * u + np.array(offsets[slot][:2])
          end = target - (half + 0.015) * u + np.array(offsets[slot][2:])
          actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
      return actions

  def gen_initial_guess(initial):
      blocks = [f for f in initial.frames if f.name.startswith("block")]
      cx = sum(b.x_pos for b in blocks) / len(blocks)
      cy = sum(b.y_pos for b in blocks) / len(blocks)
      return {"center": [cx, cy], "radius": 0.2, "phase": 0.0, "offsets": [[0.0, 0.0, 0.0, 0.0] for _ in blocks]}
  ```
