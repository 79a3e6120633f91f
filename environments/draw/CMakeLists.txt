# The drawing domain.
# SDK (installed; find_package(mops) gives mops::draw): the board, camera, strokes, the outcome
# type its tasks score, the task costs and the draw_line skill's objectives.
add_library(mops_draw SHARED sdk/src/geometry.cpp sdk/src/skill.cpp sdk/src/outcome.cpp)
add_library(mops::draw ALIAS mops_draw)
target_include_directories(mops_draw PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include>"
                                            "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(mops_draw PUBLIC mops::framework)
set_target_properties(mops_draw PROPERTIES OUTPUT_NAME mops_draw EXPORT_NAME draw VERSION ${PROJECT_VERSION} SOVERSION 0)
install(TARGETS mops_draw EXPORT mopsTargets LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(DIRECTORY sdk/include/mops/draw/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/mops/draw" FILES_MATCHING PATTERN "*.hpp")

pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
mops_add_plugin(mops_environment_draw SOURCES environment.cpp LIBRARIES mops::draw PkgConfig::CAIRO)
target_compile_definitions(mops_environment_draw PRIVATE MOPS_DRAW_PROMPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prompts")
install(DIRECTORY prompts/ DESTINATION "${CMAKE_INSTALL_DATADIR}/mops/prompts/draw")

foreach(task star pentagon hash)
  mops_add_plugin(mops_task_${task} SOURCES tasks/${task}.cpp LIBRARIES mops::draw)
endforeach()
