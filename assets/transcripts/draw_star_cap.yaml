# The reply of the replay LLM for configs/experiments/draw_star_cap.yaml (method cap): a plan with
# every number chosen by the model, written for mops.
replies:
  - |
    A plan with fixed numbers.
    ```python
    def gen_plan(state):
        import math
        points = []
        for k in range(10):
            angle = math.pi / 2 + k * math.pi / 5
            r = 0.16 if k % 2 == 0 else 0.08
            points.append((0.32 + r * math.cos(angle), 0.24 + r * math.sin(angle)))
        return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]
    ```
