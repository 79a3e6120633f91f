description: The drawing domain with the reference's commanded strokes (its numbers can be reproduced)
plugin: draw
options:
  stroke_source: commanded
