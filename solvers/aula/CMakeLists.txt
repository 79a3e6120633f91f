find_package(Ceres REQUIRED)
mops_add_plugin(mops_solver_aula SOURCES aula.cpp LIBRARIES Ceres::ceres)
