find_package(benchmark REQUIRED)

add_executable(mops_bench_program_call program_call.cpp)
target_link_libraries(mops_bench_program_call PRIVATE mops::framework benchmark::benchmark)
target_compile_definitions(mops_bench_program_call PRIVATE MOPS_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_dependencies(mops_bench_program_call mops-program-worker)
set_target_properties(mops_bench_program_call PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/benchmarks")

add_executable(mops_bench_draw_plan draw_plan.cpp)
target_link_libraries(mops_bench_draw_plan PRIVATE mops::framework mops::draw)
add_dependencies(mops_bench_draw_plan mops_solver_aula)
set_target_properties(mops_bench_draw_plan PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/benchmarks")

add_executable(mops_bench_push_action push_action.cpp)
target_link_libraries(mops_bench_push_action PRIVATE mops::framework)
add_dependencies(mops_bench_push_action mops_solver_aula mops_simulator_mujoco mops_environment_push mops_task_push_line)
set_target_properties(mops_bench_push_action PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/benchmarks")

add_executable(mops_bench_warm_start warm_start.cpp)
target_link_libraries(mops_bench_warm_start PRIVATE mops::framework mops::draw)
add_dependencies(mops_bench_warm_start mops_solver_aula)
set_target_properties(mops_bench_warm_start PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/benchmarks")
