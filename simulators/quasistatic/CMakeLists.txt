# SUNDIALS 6.4.1 (CVODE, serial vectors) from Debian's libsundials-dev, found by path (its CMake
# package names Fortran and PETSc targets Debian does not install with it). Keep Simbody out of this
# plugin and SUNDIALS out of anything that links Simbody: Simbody carries its own copy of CVODE-era
# vector functions under the same names (notes/simulators.md). Plugins load RTLD_LOCAL, so the two
# never meet in one symbol scope.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
find_library(SUNDIALS_CVODE_LIBRARY sundials_cvode REQUIRED)
find_library(SUNDIALS_NVECSERIAL_LIBRARY sundials_nvecserial REQUIRED)
mops_add_plugin(mops_simulator_quasistatic SOURCES quasistatic.cpp
                LIBRARIES ${SUNDIALS_CVODE_LIBRARY} ${SUNDIALS_NVECSERIAL_LIBRARY})
target_include_directories(mops_simulator_quasistatic SYSTEM PRIVATE ${SUNDIALS_INCLUDE_DIR})
