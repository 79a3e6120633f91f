# An out-of-tree mops task plugin: builds against an installed mops only.
#   cmake -S examples/triangle -B build-triangle -DCMAKE_PREFIX_PATH=<mops prefix>
#   cmake --build build-triangle
#   MOPS_PLUGIN_PATH=build-triangle <mops prefix>/bin/mops run examples/triangle/experiment.yaml
cmake_minimum_required(VERSION 3.25)
project(mops_triangle LANGUAGES CXX)

find_package(mops CONFIG REQUIRED)

mops_add_plugin(mops_task_triangle SOURCES triangle.cpp LIBRARIES mops::draw)

option(TRIANGLE_BROKEN_COPY "Also build a copy with a wrong plugin API version (for the loader test)" OFF)
if(TRIANGLE_BROKEN_COPY)
  mops_add_plugin(mops_task_triangle_broken SOURCES broken_api.cpp OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/broken")
endif()
