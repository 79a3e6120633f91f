# The Simbody arm drawing with a hard tip: the plugin's defaults (contact stiffness 100 MPa, hard
# plastic). It presses with ~40 N on the board, and its friction bends the 10 Hz arm by ~10 mrad:
# the star's strokes then miss each other by pixels (simulators/simbody/README.md).
description: Simbody 3.7 Panda tracking the plan (10 Hz computed-torque servo), a hard pen tip (1 mm sphere, 100 MPa Hertz/Hunt-Crossley contact) on the board
plugin: simbody
options: {}
