# Replies of the replay LLM for configs/experiments/draw_pentagon_proc3s.yaml (method proc3s), written
# for mops. The first reply's domain is too wide: many sampled plans leave the board.
replies:
  - |
    Sampled parameters for the shape, over a wide range of the board.
    ```python
    def gen_plan(state, cx, cy, radius, offsets):
        import math
        corners = []
        for k in range(5):
            angle = math.pi / 2 + k * 2 * math.pi / 5
            dx, dy = offsets[k]
            corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
        return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.1, 0.6), "cy": ContinuousSampler(0.1, 0.4),
                "radius": ContinuousSampler(0.1, 0.25), "offsets": ContinuousSampler(-0.03, 0.03, (5, 2))}
    ```
  - |
    Many samples left the board; the domain is narrowed around the board's centre.
    ```python
    def gen_plan(state, cx, cy, radius, offsets):
        import math
        corners = []
        for k in range(5):
            angle = math.pi / 2 + k * 2 * math.pi / 5
            dx, dy = offsets[k]
            corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
        return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.3, 0.34), "cy": ContinuousSampler(0.2, 0.24),
                "radius": ContinuousSampler(0.12, 0.15), "offsets": ContinuousSampler(-0.01, 0.01, (5, 2))}
    ```
  - |
    The same program, sampled again.
    ```python
    def gen_plan(state, cx, cy, radius, offsets):
        import math
        corners = []
        for k in range(5):
            angle = math.pi / 2 + k * 2 * math.pi / 5
            dx, dy = offsets[k]
            corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
        return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.3, 0.34), "cy": ContinuousSampler(0.2, 0.24),
                "radius": ContinuousSampler(0.12, 0.15), "offsets": ContinuousSampler(-0.01, 0.01, (5, 2))}
    ```
