# The Python front door: the module `mops` for Debian's /usr/bin/python3 (pybind11), and the
# `python` task plugin (task/). In the build tree the package is build/python/mops/ (put
# build/python on PYTHONPATH); `cmake --install` puts it in <prefix>/lib/python3.11/dist-packages/
# (where Debian's Python looks under /usr/local: set PYTHONPATH for another prefix).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's Python, which the worker embeds")
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module Development.Embed)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(MOPS_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/mops")
set(MOPS_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/mops" CACHE STRING
    "Where `cmake --install` puts the mops Python package (relative to the prefix)")
pybind11_add_module(mops_python MODULE NO_EXTRAS module.cpp)
target_link_libraries(mops_python PRIVATE mops::framework Boost::headers)
set_target_properties(mops_python PROPERTIES
  OUTPUT_NAME _mops
  LIBRARY_OUTPUT_DIRECTORY "${MOPS_PYTHON_PACKAGE_DIR}"
  BUILD_RPATH "${PROJECT_BINARY_DIR}/lib"
  INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
# The pure-Python half, copied next to the extension whenever it changes.
add_custom_command(OUTPUT "${MOPS_PYTHON_PACKAGE_DIR}/__init__.py"
  COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/mops/__init__.py" "${MOPS_PYTHON_PACKAGE_DIR}/__init__.py"
  DEPENDS mops/__init__.py)
add_custom_target(mops_python_package ALL DEPENDS "${MOPS_PYTHON_PACKAGE_DIR}/__init__.py")
add_dependencies(mops_python mops_python_package mops)
install(TARGETS mops_python LIBRARY DESTINATION "${MOPS_PYTHON_INSTALL_DIR}")
install(FILES mops/__init__.py DESTINATION "${MOPS_PYTHON_INSTALL_DIR}")

add_subdirectory(task)
