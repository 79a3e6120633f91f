# An out-of-tree mops method plugin: builds against an installed mops only.
#   cmake -S examples/best_of_n -B build-best-of-n -DCMAKE_PREFIX_PATH=<mops prefix>
#   cmake --build build-best-of-n
#   MOPS_PLUGIN_PATH=build-best-of-n <mops prefix>/bin/mops run examples/best_of_n/experiment.yaml
cmake_minimum_required(VERSION 3.25)
project(mops_best_of_n LANGUAGES CXX)

find_package(mops CONFIG REQUIRED)

mops_add_plugin(mops_method_best_of_n SOURCES best_of_n.cpp)
