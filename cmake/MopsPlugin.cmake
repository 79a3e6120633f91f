# mops_add_plugin(<target> SOURCES <src>... [LIBRARIES <lib>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds one plugin shared object with the flags the host expects: a MODULE library linked
# against the framework, hidden visibility (only the registration alias is exported), no
# STB_GNU_UNIQUE symbols (so it can be unloaded), C++20. In the mops tree it lands in the plugin
# directory the host scans by default; out of tree (find_package(mops)) in the build directory,
# which MOPS_PLUGIN_PATH then names.
function(mops_add_plugin target)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "mops_add_plugin(${target}): SOURCES is required")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    if(MOPS_PLUGIN_OUTPUT_DIR)
      set(ARG_OUTPUT_DIRECTORY "${MOPS_PLUGIN_OUTPUT_DIR}")
    else()
      set(ARG_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    endif()
  endif()
  if(NOT MOPS_SDK_TARGET)
    set(MOPS_SDK_TARGET mops::framework)
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${MOPS_SDK_TARGET} ${ARG_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  # g++ marks some inline statics STB_GNU_UNIQUE, which makes dlclose a no-op: a plugin could then
  # never be unloaded. Plugins are loaded RTLD_LOCAL with hidden visibility, so nothing needs them.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fno-gnu-unique)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "${target}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}"
    INSTALL_RPATH "$ORIGIN/../..")
  if(NOT ARG_NO_INSTALL AND MOPS_PLUGIN_SUBDIR)
    install(TARGETS ${target} LIBRARY DESTINATION "${MOPS_PLUGIN_SUBDIR}")
  endif()
endfunction()
