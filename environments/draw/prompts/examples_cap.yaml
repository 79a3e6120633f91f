- user: "initial=DrawState(frames=[])\nGoal: Draw a square with sides of 0.2 m."
  assistant: |
    ```python
    def gen_plan(state):
        corners = [(0.22, 0.14), (0.42, 0.14), (0.42, 0.34), (0.22, 0.34)]
        return [Action("draw_line", [*corners[i], *corners[(i + 1) % 4]]) for i in range(4)]
    ```
