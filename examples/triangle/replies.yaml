# The replay LLM's answer for experiment.yaml, written for this example.
replies:
  - |
    Three corners on a circle, 120 degrees apart; each corner has an offset for the optimiser.
    ```python
    def gen_plan(state, center, radius, offsets):
        import math
        cx, cy = center
        corners = []
        for k in range(3):
            angle = math.pi / 2 + k * 2 * math.pi / 3
            dx, dy = offsets[k]
            corners.append((cx + radius * math.cos(angle) + dx, cy + radius * math.sin(angle) + dy))
        return [Action("draw_line", [*corners[k], *corners[(k + 1) % 3]]) for k in range(3)]

    def gen_initial_guess(initial):
        return {"center": [0.32, 0.22], "radius": 0.15, "offsets": [[0.0, 0.0] for _ in range(3)]}
    ```
