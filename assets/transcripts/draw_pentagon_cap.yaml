# The reply of the replay LLM for configs/experiments/draw_pentagon_cap.yaml (method cap): a plan with
# every number chosen by the model, written for mops.
replies:
  - |
    A plan with fixed numbers.
    ```python
    def gen_plan(state):
        import math
        corners = [(0.32 + 0.14 * math.cos(math.pi / 2 + k * 2 * math.pi / 5),
                    0.22 + 0.14 * math.sin(math.pi / 2 + k * 2 * math.pi / 5)) for k in range(5)]
        return [Action("draw_line", [*corners[k], *corners[(k + 1) % 5]]) for k in range(5)]
    ```
