# The reply of the replay LLM for configs/experiments/draw_hash_cap.yaml (method cap): a plan with
# every number chosen by the model, written for mops.
replies:
  - |
    A plan with fixed numbers.
    ```python
    def gen_plan(state):
        lines = [(0.28, 0.12, 0.28, 0.36), (0.36, 0.12, 0.36, 0.36), (0.2, 0.2, 0.44, 0.2), (0.2, 0.28, 0.44, 0.28)]
        return [Action("draw_line", list(line)) for line in lines]
    ```
