description: MuJoCo 2.2.2 rigid-body dynamics with contact (servoed, torque-limited Panda; unreachable bodies frozen; settling)
plugin: mujoco
