# The reply of the replay LLM for configs/experiments/push_circle_cap.yaml (method cap), written for
# mops: the blocks pushed to six slots of a 0.2 m circle around their centre.
replies:
  - |
    A plan with fixed numbers.
    ```python
    def gen_plan(state):
        import math
        blocks = [f for f in state.frames if f.name.startswith("block")]
        cx = sum(b.x_pos for b in blocks) / len(blocks)
        cy = sum(b.y_pos for b in blocks) / len(blocks)
        blocks.sort(key=lambda b: math.atan2(b.y_pos - cy, b.x_pos - cx))
        actions = []
        for k, b in enumerate(blocks):
            theta = 2 * math.pi * k / len(blocks)
            tx, ty = cx + 0.2 * math.cos(theta), cy + 0.2 * math.sin(theta)
            dx, dy = tx - b.x_pos, ty - b.y_pos
            length = math.hypot(dx, dy)
            if length < 0.005:
                continue
            ux, uy = dx / length, dy / length
            half = max(b.size[0], b.size[1]) / 2
            actions.append(Action("push_motion", [b.x_pos - (half + 0.04) * ux, b.y_pos - (half + 0.04) * uy,
                                                  tx - (half + 0.015) * ux, ty - (half + 0.015) * uy]))
        return actions
    ```
