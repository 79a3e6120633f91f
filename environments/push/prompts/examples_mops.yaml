- user: "initial=PushState(frames=[Frame(name='green_block', x_pos=0.1, y_pos=0.25, z_pos=0.68, x_rot=0.0, y_rot=0.0, z_rot=0.0, size=[0.06, 0.06, 0.06, 0.0], color=[0, 178, 51])])\nGoal: Push the green block to x = -0.1, y = 0.35."
  assistant: |
    One push along the line from the block to the goal: it starts behind the block and ends where
    the hand leaves the block's centre on the goal; the offsets let the optimiser correct both ends.
    ```python
    def gen_plan(state, clearance, offsets):
        import numpy as np
        block = state.getFrame("green_block")
        here = np.array([block.x_pos, block.y_pos])
        goal = np.array([-0.1, 0.35])
        direction = (goal - here) / np.linalg.norm(goal - here)
        half = block.size[0] / 2
        start = here - (half + clearance) * direction + np.array(offsets[0][:2])
        end = goal - (half + 0.015) * direction + np.array(offsets[0][2:])
        return [Action("push_motion", [start[0], start[1], end[0], end[1]])]

    def gen_initial_guess(initial):
        return {"clearance": 0.04, "offsets": [[0.0, 0.0, 0.0, 0.0]]}
    ```
