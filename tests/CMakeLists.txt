find_package(GTest REQUIRED)
include(GoogleTest)

# --- Loader fixtures: deliberately broken (and one working) plugins, one directory per case. ---
set(MOPS_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set(fixture_targets "")
function(mops_fixture target dir source)
  cmake_parse_arguments(ARG "" "" "DEFINES" ${ARGN})
  mops_add_plugin(${target} SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/plugins/${source}"
                  OUTPUT_DIRECTORY "${MOPS_FIXTURE_DIR}/${dir}" NO_INSTALL)
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINES})
  set(fixture_targets ${fixture_targets} ${target} PARENT_SCOPE)
endfunction()
mops_fixture(fixture_good good good.cpp DEFINES FIXTURE_NAME="fixture_good")
mops_fixture(fixture_lifetime lifetime good.cpp DEFINES FIXTURE_NAME="fixture_lifetime")
mops_fixture(fixture_dup_a dup good.cpp DEFINES FIXTURE_NAME="fixture_dup")
mops_fixture(fixture_dup_b dup good.cpp DEFINES FIXTURE_NAME="fixture_dup")
mops_fixture(fixture_wrong_api wrong_api wrong_header.cpp
             DEFINES FIXTURE_NAME="fixture_wrong_api" FIXTURE_API=999u FIXTURE_PRINT=MOPS_BUILD_FINGERPRINT)
mops_fixture(fixture_wrong_print wrong_print wrong_header.cpp
             DEFINES FIXTURE_NAME="fixture_wrong_print" FIXTURE_API=mops::kPluginApiVersion
                     FIXTURE_PRINT="mops 0.0.1 by another compiler")
mops_fixture(fixture_throwing_factory throwing_factory throwing.cpp DEFINES FIXTURE_NAME="fixture_throwing")
mops_fixture(fixture_throwing_info throwing_info throwing.cpp
             DEFINES FIXTURE_NAME="fixture_throwing_info" THROW_IN_INFO)
# A plugin whose shared-library dependency is not on the search path (no RPATH to it).
add_library(fixture_dependency SHARED fixtures/plugins/dependency.cpp)
set_target_properties(fixture_dependency PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${MOPS_FIXTURE_DIR}/dependency_lib")
mops_fixture(fixture_missing_dependency missing_dependency good.cpp DEFINES FIXTURE_NAME="fixture_missing_dependency")
target_link_libraries(fixture_missing_dependency PRIVATE -Wl,--no-as-needed fixture_dependency)
set_target_properties(fixture_missing_dependency PROPERTIES SKIP_BUILD_RPATH ON)
add_library(fixture_no_alias MODULE fixtures/plugins/no_alias.cpp)
set_target_properties(fixture_no_alias PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${MOPS_FIXTURE_DIR}/no_alias")
list(APPEND fixture_targets fixture_no_alias)

# examples/triangle (the out-of-tree task) built here too: the Python task's equivalence test.
mops_add_plugin(fixture_triangle SOURCES "${PROJECT_SOURCE_DIR}/examples/triangle/triangle.cpp" LIBRARIES mops::draw
                OUTPUT_DIRECTORY "${MOPS_FIXTURE_DIR}/triangle" NO_INSTALL)
list(APPEND fixture_targets fixture_triangle)

set(test_definitions
  MOPS_FIXTURE_DIR="${MOPS_FIXTURE_DIR}"
  MOPS_BUILD_PLUGIN_DIR="${MOPS_PLUGIN_OUTPUT_DIR}"
  MOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MOPS_CLI="$<TARGET_FILE:mops>"
  MOPS_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The suites share one small support library (paths, temp dirs, running the CLI).
add_library(mops_test_support STATIC support/test_support.cpp)
target_include_directories(mops_test_support PUBLIC support)
target_link_libraries(mops_test_support PUBLIC mops::framework GTest::gtest)
target_compile_definitions(mops_test_support PUBLIC ${test_definitions})

function(mops_test_executable name)
  add_executable(${name} ${ARGN})
  mops_sanitizer_defaults(${name})
  target_link_libraries(${name} PRIVATE mops_test_support GTest::gtest_main nlohmann_json::nlohmann_json yaml-cpp)
  add_dependencies(${name} ${fixture_targets} mops mops-program-worker mops_llm_openai mops_llm_replay mops_solver_aula mops_solver_ipopt mops_environment_draw mops_simulator_kinematic mops_method_mops mops_method_proc3s mops_method_cap mops_method_bbo mops_task_star mops_task_pentagon mops_task_hash mops_environment_push mops_environment_push_wall mops_simulator_mujoco mops_simulator_simbody mops_simulator_quasistatic mops_task_push_circle mops_task_push_line mops_task_push_wall mops_optimizer_cmaes mops_optimizer_hill_climbing
                   mops_optimizer_random_search)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

mops_test_executable(mops_unit_tests
  unit/config_node_test.cpp
  unit/options_test.cpp
  unit/experiment_test.cpp
  unit/rng_test.cpp
  unit/evaluation_test.cpp
  unit/run_record_test.cpp
  unit/html_test.cpp
  unit/loader_test.cpp
  unit/program_test.cpp
  unit/llm_test.cpp
  unit/prompt_test.cpp
  unit/robot_model_test.cpp
  unit/trajectory_problem_test.cpp
  unit/draw_cost_test.cpp
  unit/draw_skill_test.cpp
  unit/draw_pipeline_test.cpp
  unit/program_search_test.cpp
  unit/hostile_worker_test.cpp
  unit/push_test.cpp
  unit/simbody_test.cpp
  unit/quasistatic_test.cpp)

target_link_libraries(mops_unit_tests PRIVATE mops::draw mops::push)

mops_test_executable(mops_conformance_tests
  conformance/llm/llm_conformance.cpp
  conformance/optimizer/optimizer_conformance.cpp
  conformance/solver/solver_conformance.cpp
  conformance/solver/aula_test.cpp
  conformance/method/method_conformance.cpp
  conformance/simulator/simulator_conformance.cpp
  conformance/environment/environment_conformance.cpp
  conformance/task/task_conformance.cpp
  conformance/optimizer/builtin_optimizers_test.cpp
  conformance/configs_test.cpp)

mops_test_executable(mops_cli_tests cli/cli_test.cpp cli/meta_loop_test.cpp)

# The Slurm backend against a single-node Slurm the test starts and stops itself (needs root and
# Debian's slurmctld, slurmd, slurm-client; skipped otherwise unless MOPS_REQUIRE_SLURM=1).
add_test(NAME SlurmSweep.ArrayAfteranyReportAndResubmit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh $<TARGET_FILE:mops>)
set_tests_properties(SlurmSweep.ArrayAfteranyReportAndResubmit PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     LABELS slurm RESOURCE_LOCK slurm)

# run.html and report.html in Debian's headless Chromium over the DevTools protocol (needs
# chromium and python3-websocket: scripts/setup.sh --browser; skipped otherwise unless
# MOPS_REQUIRE_BROWSER=1). Its screenshots stay in tests/browser/ of the build tree.
add_test(NAME Browser.RunAndReportPages
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/pages_test.py --mops $<TARGET_FILE:mops>
                 --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(Browser.RunAndReportPages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)

# The LLM ablation sweep (Table 1) against a local OpenAI-compatible server answering per model
# from recorded replies. Not in a sanitizer build (40 runs; the openai plugin's parsing is fuzzed
# and unit-tested there).
if(NOT MOPS_SANITIZE)
  add_test(NAME LlmAblation.SweepOverModelsOfALocalServer
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/llm_ablation_test.py --mops $<TARGET_FILE:mops>
                   --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(LlmAblation.SweepOverModelsOfALocalServer PROPERTIES TIMEOUT 600 LABELS cli)
endif()

# The Python module and the python task plugin (tests/python, Debian's python3-pytest). Not in a
# sanitizer build: Debian's Python is not instrumented.
if(NOT MOPS_SANITIZE)
  add_test(NAME Python.Pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Pytest PROPERTIES TIMEOUT 600 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOPS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MOPS_TRIANGLE_PLUGIN_DIR=${MOPS_FIXTURE_DIR}/triangle")
endif()
