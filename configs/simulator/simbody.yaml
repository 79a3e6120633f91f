# The Simbody arm drawing with a whiteboard marker: a felt tip, contact stiffness 1 MPa (the plugin's
# own default, 100 MPa, is a hard tool's, chosen so that a tool driven through a plane stops within
# 5 mm). On the board the marker presses with ~1 N instead of ~40 N, so its friction bends the
# compliant arm far less (simulators/simbody/README.md has the measurements). The hard tip:
# `simbody_hard`.
description: Simbody 3.7 Panda tracking the plan (10 Hz computed-torque servo), a felt-tip marker (1 mm sphere, 1 MPa Hertz/Hunt-Crossley contact) on the board
plugin: simbody
options:
  stiffness: 1.0e6
