description: The drawing domain; strokes are the ink the pen really left (executed)
plugin: draw
