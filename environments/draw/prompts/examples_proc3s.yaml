- user: "State: DrawState(frames=[])\nGoal: Draw a square with sides of 0.2 m."
  assistant: |
    ```python
    def gen_plan(state, cx, cy, side):
        h = side / 2
        corners = [(cx - h, cy - h), (cx + h, cy - h), (cx + h, cy + h), (cx - h, cy + h)]
        return [Action("draw_line", [*corners[i], *corners[(i + 1) % 4]]) for i in range(4)]

    def gen_domain(initial):
        return {"cx": ContinuousSampler(0.15, 0.49), "cy": ContinuousSampler(0.15, 0.33),
                "side": ContinuousSampler(0.15, 0.25)}
    ```
