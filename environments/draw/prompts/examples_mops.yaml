- user: "initial=DrawState(frames=[])\nGoal: Draw a square with sides of 0.2 m."
  assistant: |
    A square has four corners; each gets its own offset so the optimiser can correct the perspective.
    ```python
    def gen_plan(state, center, side, offsets):
        cx, cy = center
        h = side / 2
        corners = [(cx - h, cy - h), (cx + h, cy - h), (cx + h, cy + h), (cx - h, cy + h)]
        corners = [(x + dx, y + dy) for (x, y), (dx, dy) in zip(corners, offsets)]
        return [Action("draw_line", [*corners[i], *corners[(i + 1) % 4]]) for i in range(4)]

    def gen_initial_guess(initial):
        return {"center": [0.32, 0.24], "side": 0.2, "offsets": [[0.0, 0.0] for _ in range(4)]}
    ```
