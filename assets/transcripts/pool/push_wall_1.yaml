# Replay pool for Fig. 6 (configs/paper/feedback_push.yaml), push_wall, seed 1: written for mops,
# not recorded. Right the first time: the first reply is already the program push_wall_mops.yaml
# ends with; the follow-ups keep it.
replies:
- |
  Three pushes take the block around the wall's near end and onto the target: towards the
  robot past the wall, along x below it, and a short push against the block's long side onto the
  target's y; the optimiser tunes the detour and every push's ends.
  ```python
  def gen_plan(state, via_y, offsets):
      block = state.getFrame("big_red_block")
      target = state.getFrame("target_pose")
      # The block is turned 90 degrees: its 0.2 m side lies along x, its 0.1 m side along y.
      half_x, half_y = block.size[1] / 2, block.size[0] / 2
      # 1) push it towards the robot until it is past the wall's near end,
      first = [block.x_pos, block.y_pos + half_y + 0.07, block.x_pos, via_y + half_y + 0.015]
      # 2) then along x, below the wall, onto the target's x,
      second = [block.x_pos - half_x - 0.07, via_y, target.x_pos - half_x - 0.015, via_y]
      # 3) and a short push from the robot's side onto the target's y.
      third = [target.x_pos, via_y - half_y - 0.07, target.x_pos, target.y_pos - half_y - 0.015]
      return [Action("push_motion", [p + o for p, o in zip(push, offset)])
              for push, offset in zip([first, second, third], offsets)]

  def gen_initial_guess(initial):
      return {"via_y": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]}
  ```
- |
  The plan keeps its structure; the optimiser continues from it.
  ```python
  def gen_plan(state, via_y, offsets):
      block = state.getFrame("big_red_block")
      target = state.getFrame("target_pose")
      # The block is turned 90 degrees: its 0.2 m side lies along x, its 0.1 m side along y.
      half_x, half_y = block.size[1] / 2, block.size[0] / 2
      # 1) push it towards the robot until it is past the wall's near end,
      first = [block.x_pos, block.y_pos + half_y + 0.07, block.x_pos, via_y + half_y + 0.015]
      # 2) then along x, below the wall, onto the target's x,
      second = [block.x_pos - half_x - 0.07, via_y, target.x_pos - half_x - 0.015, via_y]
      # 3) and a short push from the robot's side onto the target's y.
      third = [target.x_pos, via_y - half_y - 0.07, target.x_pos, target.y_pos - half_y - 0.015]
      return [Action("push_motion", [p + o for p, o in zip(push, offset)])
              for push, offset in zip([first, second, third], offsets)]

  def gen_initial_guess(initial):
      return {"via_y": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]}
  ```
- |
  The plan keeps its structure; the optimiser continues from it.
  ```python
  def gen_plan(state, via_y, offsets):
      block = state.getFrame("big_red_block")
      target = state.getFrame("target_pose")
      # The block is turned 90 degrees: its 0.2 m side lies along x, its 0.1 m side along y.
      half_x, half_y = block.size[1] / 2, block.size[0] / 2
      # 1) push it towards the robot until it is past the wall's near end,
      first = [block.x_pos, block.y_pos + half_y + 0.07, block.x_pos, via_y + half_y + 0.015]
      # 2) then along x, below the wall, onto the target's x,
      second = [block.x_pos - half_x - 0.07, via_y, target.x_pos - half_x - 0.015, via_y]
      # 3) and a short push from the robot's side onto the target's y.
      third = [target.x_pos, via_y - half_y - 0.07, target.x_pos, target.y_pos - half_y - 0.015]
      return [Action("push_motion", [p + o for p, o in zip(push, offset)])
              for push, offset in zip([first, second, third], offsets)]

  def gen_initial_guess(initial):
      return {"via_y": 0.1, "offsets": [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]}
  ```
