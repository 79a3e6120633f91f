# Replies of the replay LLM for configs/experiments/draw_hash_proc3s.yaml (method proc3s), written
# for mops. The first reply's domain is too wide: many sampled plans leave the board.
replies:
  - |
    Sampled parameters for the shape, over a wide range of the board.
    ```python
    def gen_plan(state, cx, cy, size, offsets):
        s = size / 2
        t = size / 6
        lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
                 (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
        return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
                for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.1, 0.6), "cy": ContinuousSampler(0.1, 0.4),
                "size": ContinuousSampler(0.1, 0.35), "offsets": ContinuousSampler(-0.03, 0.03, (4, 4))}
    ```
  - |
    Many samples left the board; the domain is narrowed around the board's centre.
    ```python
    def gen_plan(state, cx, cy, size, offsets):
        s = size / 2
        t = size / 6
        lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
                 (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
        return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
                for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.3, 0.34), "cy": ContinuousSampler(0.22, 0.26),
                "size": ContinuousSampler(0.2, 0.26), "offsets": ContinuousSampler(-0.01, 0.01, (4, 4))}
    ```
  - |
    The same program, sampled again.
    ```python
    def gen_plan(state, cx, cy, size, offsets):
        s = size / 2
        t = size / 6
        lines = [(cx - t, cy - s, cx - t, cy + s), (cx + t, cy - s, cx + t, cy + s),
                 (cx - s, cy - t, cx + s, cy - t), (cx - s, cy + t, cx + s, cy + t)]
        return [Action("draw_line", [x0 + a, y0 + b, x1 + c, y1 + d])
                for (x0, y0, x1, y1), (a, b, c, d) in zip(lines, offsets)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.3, 0.34), "cy": ContinuousSampler(0.22, 0.26),
                "size": ContinuousSampler(0.2, 0.26), "offsets": ContinuousSampler(-0.01, 0.01, (4, 4))}
    ```
