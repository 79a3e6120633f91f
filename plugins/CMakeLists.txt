# Simulator plugins.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mops_add_plugin(mops_simulator_kinematic SOURCES kinematic/kinematic.cpp LIBRARIES PkgConfig::CAIRO)

# The template must keep compiling: built here, outside the directories the host scans.
mops_add_plugin(mops_template_task SOURCES template/my_task.cpp OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/template"
                NO_INSTALL)
