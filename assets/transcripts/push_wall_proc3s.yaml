# Replies of the replay LLM for configs/experiments/push_wall_proc3s.yaml (method proc3s), written for
# mops: the two pushes around the wall with a sampled passage and push offsets.
replies:
  - |
    Two pushes around the wall, with a sampled passage below it and sampled offsets.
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

    def gen_domain(initial):
        return {"via_y": ContinuousSampler(0.05, 0.13), "offsets": ContinuousSampler(-0.03, 0.03, (2, 4))}
    ```
  - |
    Two pushes around the wall, with a sampled passage below it and sampled offsets.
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

    def gen_domain(initial):
        return {"via_y": ContinuousSampler(0.05, 0.13), "offsets": ContinuousSampler(-0.03, 0.03, (2, 4))}
    ```
  - |
    Two pushes around the wall, with a sampled passage below it and sampled offsets.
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

    def gen_domain(initial):
        return {"via_y": ContinuousSampler(0.05, 0.13), "offsets": ContinuousSampler(-0.03, 0.03, (2, 4))}
    ```
