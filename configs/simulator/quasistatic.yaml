# Planar quasi-static pushing on CVODE (simulators/quasistatic/README.md): a cheap screening model
# for the push tasks; pair it with run.validate.simulator=mujoco.
description: Planar quasi-static pushing (limit surface, friction cone), event by event on SUNDIALS CVODE; the robot replayed
plugin: quasistatic
