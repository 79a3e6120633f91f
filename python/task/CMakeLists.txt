# The `python` task plugin: a shell without Python symbols (loaded by every process that scans
# the plugins) and its implementation in python/ beside it (not a plugin: the registry does not
# scan subfolders), which the shell loads on first use after libpython where the process has none.
mops_add_plugin(mops_task_python SOURCES python_task.cpp)
target_include_directories(mops_task_python PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
get_filename_component(mops_libpython_real "${Python3_LIBRARY_RELEASE}" REALPATH)
if(NOT mops_libpython_real)
  list(GET Python3_LIBRARIES 0 mops_libpython_real)
  get_filename_component(mops_libpython_real "${mops_libpython_real}" REALPATH)
endif()
target_compile_definitions(mops_task_python PRIVATE MOPS_LIBPYTHON="${mops_libpython_real}")
target_link_libraries(mops_task_python PRIVATE ${CMAKE_DL_LIBS})

add_library(mops_python_cost MODULE python_cost.cpp)
target_include_directories(mops_python_cost PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
# pybind11::module: the headers, Python's symbols left to the process (never a second libpython).
target_link_libraries(mops_python_cost PRIVATE pybind11::module mops::framework)
set_target_properties(mops_python_cost PROPERTIES
  PREFIX "" OUTPUT_NAME mops_python_cost
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${MOPS_PLUGIN_OUTPUT_DIR}/python"
  INSTALL_RPATH "$ORIGIN/../../..")
add_dependencies(mops_task_python mops_python_cost)
install(TARGETS mops_python_cost LIBRARY DESTINATION "${MOPS_PLUGIN_SUBDIR}/python")
