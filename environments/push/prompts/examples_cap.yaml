- user: "initial=PushState(frames=[Frame(name='green_block', x_pos=0.1, y_pos=0.25, z_pos=0.68, x_rot=0.0, y_rot=0.0, z_rot=0.0, size=[0.06, 0.06, 0.06, 0.0], color=[0, 178, 51])])\nGoal: Push the green block to x = -0.1, y = 0.35."
  assistant: |
    ```python
    def gen_plan(state):
        import math
        block = state.getFrame("green_block")
        dx, dy = -0.1 - block.x_pos, 0.35 - block.y_pos
        length = math.hypot(dx, dy)
        ux, uy = dx / length, dy / length
        back = block.size[0] / 2 + 0.04
        ahead = block.size[0] / 2 + 0.015
        return [Action("push_motion", [block.x_pos - back * ux, block.y_pos - back * uy,
                                       -0.1 - ahead * ux, 0.35 - ahead * uy])]
    ```
