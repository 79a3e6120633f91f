# Replies of the replay LLM for configs/experiments/push_line_proc3s.yaml (method proc3s), written for
# mops: the line plan with a sampled angle, spacing and push offsets.
replies:
  - |
    Sampled line parameters and push offsets.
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

    def gen_domain(initial):
        n = len([f for f in initial.frames if f.name.startswith("block")])
        return {"angle": ContinuousSampler(-0.3, 0.3), "spacing": ContinuousSampler(0.08, 0.12),
                "offsets": ContinuousSampler(-0.03, 0.03, (n, 4))}
    ```
  - |
    Sampled line parameters and push offsets.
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

    def gen_domain(initial):
        n = len([f for f in initial.frames if f.name.startswith("block")])
        return {"angle": ContinuousSampler(-0.3, 0.3), "spacing": ContinuousSampler(0.08, 0.12),
                "offsets": ContinuousSampler(-0.03, 0.03, (n, 4))}
    ```
  - |
    Sampled line parameters and push offsets.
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

    def gen_domain(initial):
        n = len([f for f in initial.frames if f.name.startswith("block")])
        return {"angle": ContinuousSampler(-0.3, 0.3), "spacing": ContinuousSampler(0.08, 0.12),
                "offsets": ContinuousSampler(-0.03, 0.03, (n, 4))}
    ```
