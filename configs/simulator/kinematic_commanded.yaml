description: Kinematic playback with the reference's commanded strokes (its numbers can be reproduced)
plugin: kinematic
options:
  stroke_source: commanded
