description: MuJoCo as the reference played pushes - 5 ms steps, nothing frozen, no settling (pair with the push environment's reference_compat)
plugin: mujoco
options:
  timestep: 0.005
  settle_time: 0
  freeze_unreachable: false
