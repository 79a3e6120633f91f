# Simulator plugins (level 3: play a trajectory, report a domain-free rollout).
add_subdirectory(kinematic)
add_subdirectory(mujoco)
add_subdirectory(simbody)
add_subdirectory(quasistatic)
