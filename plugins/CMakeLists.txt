# The template must keep compiling: built here, outside the directories the host scans.
mops_add_plugin(mops_template_task SOURCES template/my_task.cpp LIBRARIES mops::draw
                OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/template" NO_INSTALL)
