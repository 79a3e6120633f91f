# The Simbody arm drawing with a soft tip: contact stiffness 1 MPa (the order of a felt marker's tip)
# instead of the plugin's 100 MPa (hard plastic; chosen so that a tool driven through a plane stops
# within 5 mm). On the board the pen then presses with ~1 N instead of ~40 N, so its friction bends
# the compliant arm far less (simulators/simbody/README.md has the measurements). A validation
# preset for drawing: `run.validate.simulator=simbody_marker`.
description: Simbody 3.7 Panda with a felt-tip pen (1 MPa contact), computed-torque servo
plugin: simbody
options:
  stiffness: 1.0e6
