description: Simbody - the arm as a torque-limited multibody tracking the plan (10 Hz computed-torque servo), the pen tip a 1 mm sphere in Hertz/Hunt-Crossley contact with the board
plugin: simbody
options: {}
