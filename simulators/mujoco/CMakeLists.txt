# MuJoCo 2.2.2 from Debian's libmujoco-dev. Found by path, not through the package's CMake config,
# which names a non-existent /usr/include/libqhull_r include directory (notes/simulators.md).
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
mops_add_plugin(mops_simulator_mujoco SOURCES mujoco.cpp LIBRARIES ${MUJOCO_LIBRARY})
target_include_directories(mops_simulator_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})

