# Simulator plugins.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mops_add_plugin(mops_simulator_kinematic SOURCES kinematic/kinematic.cpp LIBRARIES PkgConfig::CAIRO)
