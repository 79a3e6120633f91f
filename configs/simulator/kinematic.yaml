description: Kinematic playback; strokes are the ink the pen really left (executed)
plugin: kinematic
options:
  stroke_source: executed
