# The reply of the replay LLM for configs/experiments/push_wall_cap.yaml (method cap), written for mops:
# two pushes around the wall with fixed numbers.
replies:
  - |
    A plan with fixed numbers.
    ```python
    def gen_plan(state):
        return [Action("push_motion", [-0.3, 0.42, -0.3, 0.165]), Action("push_motion", [-0.47, 0.1, 0.285, 0.1])]
    ```
