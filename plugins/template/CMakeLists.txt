# Out of tree, a plugin's whole CMakeLists.txt is:
cmake_minimum_required(VERSION 3.25)
project(my_task LANGUAGES CXX)
find_package(mops CONFIG REQUIRED)            # -DCMAKE_PREFIX_PATH=<where mops is installed>
mops_add_plugin(my_task SOURCES my_task.cpp LIBRARIES mops::draw)  # lands in the build directory: point MOPS_PLUGIN_PATH at it
