configure_file(include/mops/version.hpp.in "${PROJECT_BINARY_DIR}/generated/include/mops/version.hpp" @ONLY)

add_library(mops_framework SHARED
  config/config_node.cpp
  config/error.cpp
  config/experiment.cpp
  config/log.cpp
  config/options.cpp
  config/suggest.cpp
  plugin/conformance.cpp
  plugin/interfaces.cpp
  plugin/plugin.cpp
  plugin/registry.cpp
  robot/benchmark_problems.cpp
  robot/panda.cpp
  robot/robot_model.cpp
  robot/scene.cpp
  robot/trajectory_problem.cpp
  program/program.cpp
  program/protocol.cpp
  program/prompt.cpp
  program/transcript.cpp
  engine/evaluation.cpp
  engine/optimizer.cpp
  engine/plan_evaluation.cpp
  engine/program_search.cpp
  engine/rng.cpp
  engine/runner.cpp
  engine/test_functions.cpp
  record/html.cpp
  record/run_record.cpp
)
add_library(mops::framework ALIAS mops_framework)
target_include_directories(mops_framework PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
# std::filesystem in Boost.DLL's API (no Boost.Filesystem); part of the plugin ABI, hence PUBLIC.
target_compile_definitions(mops_framework PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE MOPS_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets" MOPS_SOURCE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
target_link_libraries(mops_framework
  PUBLIC Boost::headers Eigen3::Eigen ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
set_target_properties(mops_framework PROPERTIES OUTPUT_NAME mops_framework VERSION ${PROJECT_VERSION} SOVERSION 0)
install(TARGETS mops_framework EXPORT mopsTargets LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
# The SDK a plugin author links: the framework and its public headers.
add_library(mops_sdk INTERFACE)
target_link_libraries(mops_sdk INTERFACE mops_framework)
set_target_properties(mops_sdk PROPERTIES EXPORT_NAME sdk)
install(TARGETS mops_sdk EXPORT mopsTargets)
install(DIRECTORY include/mops/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/mops" FILES_MATCHING PATTERN "*.hpp")
install(FILES "${PROJECT_BINARY_DIR}/generated/include/mops/version.hpp" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/mops")

find_package(CLI11 REQUIRED)
add_executable(mops cli/main.cpp cli/bench.cpp cli/program.cpp cli/sweep.cpp cli/report.cpp)
target_link_libraries(mops PRIVATE mops::framework CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(mops mops-program-worker)
mops_sanitizer_defaults(mops)
install(TARGETS mops RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# --- The program sandbox worker: Debian's CPython (not the pyenv one on PATH), numpy, seccomp. ---
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's Python, which the worker embeds")
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Embed)
find_package(pybind11 2.10 CONFIG REQUIRED)
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
file(READ program/prelude.py MOPS_PRELUDE_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS program/prelude.py)
configure_file(program/prelude_source.cpp.in "${PROJECT_BINARY_DIR}/generated/prelude_source.cpp" @ONLY)
add_executable(mops-program-worker program/worker_main.cpp "${PROJECT_BINARY_DIR}/generated/prelude_source.cpp")
target_include_directories(mops-program-worker PRIVATE program)
target_link_libraries(mops-program-worker PRIVATE pybind11::embed PkgConfig::SECCOMP)
set_target_properties(mops-program-worker PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/libexec/mops")
if(MOPS_SANITIZE)
  target_compile_options(mops-program-worker PRIVATE -fno-sanitize=all)
  target_link_options(mops-program-worker PRIVATE -fno-sanitize=all)
endif()
install(TARGETS mops-program-worker RUNTIME DESTINATION "${CMAKE_INSTALL_LIBEXECDIR}/mops")
