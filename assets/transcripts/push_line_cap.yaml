# The reply of the replay LLM for configs/experiments/push_line_cap.yaml (method cap), written for mops:
# every block pushed straight onto a horizontal line through the blocks' centre, 0.1 m apart.
replies:
  - |
    A plan with fixed numbers.
    ```python
    def gen_plan(state):
        import numpy as np
        blocks = sorted([f for f in state.frames if f.name.startswith("block")], key=lambda b: b.x_pos)
        cy = sum(b.y_pos for b in blocks) / len(blocks)
        cx = sum(b.x_pos for b in blocks) / len(blocks)
        actions = []
        for k, b in enumerate(blocks):
            target = np.array([cx + (k - 2.5) * 0.1, cy])
            here = np.array([b.x_pos, b.y_pos])
            if np.linalg.norm(target - here) < 0.005:
                continue
            u = (target - here) / np.linalg.norm(target - here)
            half = max(b.size[0], b.size[1]) / 2
            start = here - (half + 0.04) * u
            end = target - (half + 0.015) * u
            actions.append(Action("push_motion", [start[0], start[1], end[0], end[1]]))
        return actions
    ```
