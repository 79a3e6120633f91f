# Domains (environments) and their task plugins.
add_library(mops_draw_geometry STATIC draw/draw_geometry.cpp draw/draw_skill.cpp)
target_include_directories(mops_draw_geometry PUBLIC draw)
target_link_libraries(mops_draw_geometry PUBLIC mops::framework)
set_target_properties(mops_draw_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
