# Three Code-as-Policies programs for the star, as three independent samples of one prompt would
# give them: a pentagram (five lines: the wrong shape), a star, and a smaller star.
replies:
  - |
    A five-pointed star as a pentagram.
    ```python
    def gen_plan(state):
        import math
        points = [(0.32 + 0.15 * math.cos(math.pi / 2 + k * 2 * math.pi / 5),
                   0.24 + 0.15 * math.sin(math.pi / 2 + k * 2 * math.pi / 5)) for k in range(5)]
        order = [0, 2, 4, 1, 3]
        return [Action("draw_line", [*points[order[k]], *points[order[(k + 1) % 5]]]) for k in range(5)]
    ```
  - |
    Ten lines through alternating outer and inner points.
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
  - |
    A smaller star, centred on the board.
    ```python
    def gen_plan(state):
        import math
        points = []
        for k in range(10):
            angle = -math.pi / 2 + k * math.pi / 5
            r = 0.12 if k % 2 == 0 else 0.06
            points.append((0.32 + r * math.cos(angle), 0.24 + r * math.sin(angle)))
        return [Action("draw_line", [*points[k], *points[(k + 1) % 10]]) for k in range(10)]
    ```
