# Simulator plugins.
mops_add_plugin(mops_simulator_kinematic SOURCES kinematic/kinematic.cpp)
