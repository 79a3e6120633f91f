# The pushing domain.
# SDK (installed; find_package(mops) gives mops::push): the scenes, the outcome type its tasks
# score, the task costs and the push_motion skill's objectives.
add_library(mops_push SHARED sdk/src/scene.cpp sdk/src/skill.cpp sdk/src/outcome.cpp sdk/src/costs.cpp)
add_library(mops::push ALIAS mops_push)
target_include_directories(mops_push PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include>"
                                            "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(mops_push PUBLIC mops::framework)
set_target_properties(mops_push PROPERTIES OUTPUT_NAME mops_push EXPORT_NAME push VERSION ${PROJECT_VERSION} SOVERSION 0)
install(TARGETS mops_push EXPORT mopsTargets LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(DIRECTORY sdk/include/mops/push/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/mops/push" FILES_MATCHING PATTERN "*.hpp")

pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mops_add_plugin(mops_environment_push SOURCES environment.cpp LIBRARIES mops::push PkgConfig::CAIRO)
target_compile_definitions(mops_environment_push PRIVATE MOPS_PUSH_PROMPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prompts")
# push_wall: the same environment with the wall scene by default (the push_wall task's environment).
mops_add_plugin(mops_environment_push_wall SOURCES environment.cpp LIBRARIES mops::push PkgConfig::CAIRO)
target_compile_definitions(mops_environment_push_wall PRIVATE MOPS_PUSH_PROMPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prompts"
                                                              MOPS_PUSH_WALL)
install(DIRECTORY prompts/ DESTINATION "${CMAKE_INSTALL_DATADIR}/mops/prompts/push")

foreach(task circle line wall)
  mops_add_plugin(mops_task_push_${task} SOURCES tasks/${task}.cpp LIBRARIES mops::push)
endforeach()
