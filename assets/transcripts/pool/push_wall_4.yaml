# Replay pool for Fig. 6 (configs/paper/feedback_push.yaml), push_wall, seed 4: written for mops,
# not recorded. Two flaws in a row: the first reply has no code at all, the second is the first
# reply of push_wall_mops.yaml (its flaw), only the third goes around the wall (that transcript's
# second reply, two pushes).
replies:
- |
  I would push the red block around the wall's near end and then onto the target, and let the optimiser adjust where each push starts and ends.
- |
  One straight push from behind the block to the target; the optimiser tunes both ends.
  ```python
  def gen_plan(state, offsets):
      import numpy as np
      block = state.getFrame("big_red_block")
      target = state.getFrame("target_pose")
      here = np.array([block.x_pos, block.y_pos])
      goal = np.array([target.x_pos, target.y_pos])
      u = (goal - here) / np.linalg.norm(goal - here)
      start = here - 0.15 * u + np.array(offsets[0][:2])
      end = goal - 0.115 * u + np.array(offsets[0][2:])
      return [Action("push_motion", [start[0], start[1], end[0], end[1]])]

  def gen_initial_guess(initial):
      return {"offsets": [[0.0, 0.0, 0.0, 0.0]]}
  ```
- |
  The straight path runs into the wall, which stops the block. Two pushes go around it: first towards
  the robot, past the wall's near end, then along x onto the target.
  ```python
  def gen_plan(state, via_y, offsets):
      block = state.getFrame("big_red_block")
      target = state.getFrame("target_pose")
      # The block is turned 90 degrees: its 0.2 m side lies along x, its 0.1 m side along y.
      half_x, half_y = block.size[1] / 2, block.size[0] / 2
      # 1) push it towards the robot until it is past the wall's near end,
      first = [block.x_pos, block.y_pos + half_y + 0.07, block.x_pos, via_y + half_y + 0.015]
      # 2) then along x, below the wall, onto the target.
      second = [block.x_pos - half_x - 0.07, via_y, target.x_pos - half_x - 0.015, via_y]
      return [Action("push_motion", [p + o for p, o in zip(push, offset)])
              for push, offset in zip([first, second], offsets)]

  def gen_initial_guess(initial):
      return {"via_y": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]}
  ```
