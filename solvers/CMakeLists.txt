# Trajectory solver plugins (level 3).
add_subdirectory(aula)
add_subdirectory(ipopt)
