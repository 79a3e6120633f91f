# Replies of the replay LLM for configs/experiments/push_circle_proc3s.yaml (method proc3s), written for
# mops: the circle plan with a sampled centre, radius, phase and push offsets.
replies:
  - |
    Sampled circle parameters and push offsets.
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

    def gen_domain(initial):
        blocks = [f for f in initial.frames if f.name.startswith("block")]
        cx = sum(b.x_pos for b in blocks) / len(blocks)
        cy = sum(b.y_pos for b in blocks) / len(blocks)
        return {"center": ContinuousSampler(min(cx, cy) - 0.05, max(cx, cy) + 0.05, (2,)),
                "radius": ContinuousSampler(0.18, 0.22), "phase": ContinuousSampler(0.0, 1.05),
                "offsets": ContinuousSampler(-0.03, 0.03, (len(blocks), 4))}
    ```
  - |
    Sampled circle parameters and push offsets.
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

    def gen_domain(initial):
        blocks = [f for f in initial.frames if f.name.startswith("block")]
        cx = sum(b.x_pos for b in blocks) / len(blocks)
        cy = sum(b.y_pos for b in blocks) / len(blocks)
        return {"center": ContinuousSampler(min(cx, cy) - 0.05, max(cx, cy) + 0.05, (2,)),
                "radius": ContinuousSampler(0.18, 0.22), "phase": ContinuousSampler(0.0, 1.05),
                "offsets": ContinuousSampler(-0.03, 0.03, (len(blocks), 4))}
    ```
  - |
    Sampled circle parameters and push offsets.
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

    def gen_domain(initial):
        blocks = [f for f in initial.frames if f.name.startswith("block")]
        cx = sum(b.x_pos for b in blocks) / len(blocks)
        cy = sum(b.y_pos for b in blocks) / len(blocks)
        return {"center": ContinuousSampler(min(cx, cy) - 0.05, max(cx, cy) + 0.05, (2,)),
                "radius": ContinuousSampler(0.18, 0.22), "phase": ContinuousSampler(0.0, 1.05),
                "offsets": ContinuousSampler(-0.03, 0.03, (len(blocks), 4))}
    ```
