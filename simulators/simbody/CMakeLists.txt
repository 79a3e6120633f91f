# Simbody 3.7 from Debian's libsimbody-dev, through its pkg-config file. Everything that includes a
# Simbody header is arm.cpp, an object library compiled as C++17 (Simbody's operator== overloads are
# ambiguous under C++20) and without NDEBUG (Debian's Simbody is built without it and a debug-only
# member changes a class layout: notes/simulators.md). Keep SUNDIALS out of this plugin.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMBODY REQUIRED simbody)
add_library(mops_simbody_arm OBJECT arm.cpp)
set_target_properties(mops_simbody_arm PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_STANDARD 17
                      CXX_STANDARD_REQUIRED ON CXX_VISIBILITY_PRESET hidden)
target_include_directories(mops_simbody_arm SYSTEM PRIVATE ${SIMBODY_INCLUDE_DIRS})
target_link_libraries(mops_simbody_arm PRIVATE Eigen3::Eigen)
target_compile_options(mops_simbody_arm PRIVATE -UNDEBUG)
mops_add_plugin(mops_simulator_simbody SOURCES simbody.cpp $<TARGET_OBJECTS:mops_simbody_arm>
                LIBRARIES ${SIMBODY_LINK_LIBRARIES})
