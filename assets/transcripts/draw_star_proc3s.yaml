# Replies of the replay LLM for configs/experiments/draw_star_proc3s.yaml (method proc3s), written
# for mops. The first reply's domain is too wide: many sampled plans leave the board.
replies:
  - |
    Sampled parameters for the shape, over a wide range of the board.
    ```python
    def gen_plan(state, cx, cy, outer_radius, inner_ratio, offsets):
        import math
        points = []
        for k in range(10):
            angle = math.pi / 2 + k * math.pi / 5
            r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
            dx, dy = offsets[k]
            points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
        return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.1, 0.6), "cy": ContinuousSampler(0.1, 0.4),
                "outer_radius": ContinuousSampler(0.1, 0.2), "inner_ratio": ContinuousSampler(0.3, 0.7),
                "offsets": ContinuousSampler(-0.03, 0.03, (10, 2))}
    ```
  - |
    Many samples left the board; the domain is narrowed around the board's centre.
    ```python
    def gen_plan(state, cx, cy, outer_radius, inner_ratio, offsets):
        import math
        points = []
        for k in range(10):
            angle = math.pi / 2 + k * math.pi / 5
            r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
            dx, dy = offsets[k]
            points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
        return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.3, 0.34), "cy": ContinuousSampler(0.22, 0.26),
                "outer_radius": ContinuousSampler(0.14, 0.17), "inner_ratio": ContinuousSampler(0.45, 0.55),
                "offsets": ContinuousSampler(-0.01, 0.01, (10, 2))}
    ```
  - |
    The same program, sampled again.
    ```python
    def gen_plan(state, cx, cy, outer_radius, inner_ratio, offsets):
        import math
        points = []
        for k in range(10):
            angle = math.pi / 2 + k * math.pi / 5
            r = outer_radius if k % 2 == 0 else outer_radius * inner_ratio
            dx, dy = offsets[k]
            points.append((cx + r * math.cos(angle) + dx, cy + r * math.sin(angle) + dy))
        return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.3, 0.34), "cy": ContinuousSampler(0.22, 0.26),
                "outer_radius": ContinuousSampler(0.14, 0.17), "inner_ratio": ContinuousSampler(0.45, 0.55),
                "offsets": ContinuousSampler(-0.01, 0.01, (10, 2))}
    ```
