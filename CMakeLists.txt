cmake_minimum_required(VERSION 3.25)
project(mops VERSION 0.1.0 LANGUAGES CXX)

# One tree, one set of flags for the host and every plugin (style.md §3).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(MOPS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MOPS_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(MOPS_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
set(MOPS_SANITIZE "" CACHE STRING "Sanitizers for the host, plugins and tests, e.g. address,undefined (empty: none)")
if(MOPS_SANITIZE)
  # The sandbox worker embeds CPython and locks itself down with seccomp; it is left unsanitized
  # (framework/CMakeLists.txt), everything else is built with the sanitizers, failures fatal.
  add_compile_options(-fsanitize=${MOPS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MOPS_SANITIZE})
  add_library(mops_sanitizer_defaults OBJECT cmake/asan_defaults.cpp)
endif()
# The sanitizer defaults of the executables of a MOPS_SANITIZE build (no-op otherwise).
function(mops_sanitizer_defaults target)
  if(MOPS_SANITIZE)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:mops_sanitizer_defaults>)
  endif()
endfunction()

# The build tree mirrors the install tree, so the host finds its plugins the same way in both:
#   bin/mops, lib/libmops_framework.so, lib/mops/plugins/*.so, share/mops/configs
include(GNUInstallDirs)
set(MOPS_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/mops/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(MOPS_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${MOPS_PLUGIN_SUBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# g++ 12 reports false -Wrestrict positives inside libstdc++ string code (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(PkgConfig REQUIRED)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(MopsPlugin)

add_subdirectory(framework)
add_subdirectory(methods)
add_subdirectory(llm)
add_subdirectory(optimizers)
add_subdirectory(solvers)
add_subdirectory(simulators)
add_subdirectory(environments)
add_subdirectory(plugins)
# The Python module and the python task (not in a sanitizer build: Debian's Python is not instrumented).
if(NOT MOPS_SANITIZE)
  add_subdirectory(python)
endif()

if(MOPS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOPS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(MOPS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

install(DIRECTORY configs/ DESTINATION "${CMAKE_INSTALL_DATADIR}/mops/configs")

# The CMake package of the SDK: find_package(mops CONFIG) gives mops::sdk and mops_add_plugin().
include(CMakePackageConfigHelpers)
set(MOPS_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/mops")
install(EXPORT mopsTargets NAMESPACE mops:: DESTINATION "${MOPS_CMAKE_DIR}")
configure_package_config_file(cmake/mopsConfig.cmake.in "${PROJECT_BINARY_DIR}/mopsConfig.cmake"
                              INSTALL_DESTINATION "${MOPS_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/mopsConfigVersion.cmake" COMPATIBILITY ExactVersion)
install(FILES "${PROJECT_BINARY_DIR}/mopsConfig.cmake" "${PROJECT_BINARY_DIR}/mopsConfigVersion.cmake"
              cmake/MopsPlugin.cmake DESTINATION "${MOPS_CMAKE_DIR}")
install(DIRECTORY assets/ DESTINATION "${CMAKE_INSTALL_DATADIR}/mops/assets")
