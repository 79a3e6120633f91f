# Optimiser (level 2) and trajectory solver (level 3) plugins.
mops_add_plugin(mops_optimizer_cmaes SOURCES cmaes/cmaes.cpp LIBRARIES Eigen3::Eigen)
mops_add_plugin(mops_optimizer_hill_climbing SOURCES hill_climbing/hill_climbing.cpp)
mops_add_plugin(mops_optimizer_random_search SOURCES random_search/random_search.cpp)
find_package(Ceres REQUIRED)
mops_add_plugin(mops_solver_aula SOURCES aula/aula.cpp LIBRARIES Ceres::ceres)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
mops_add_plugin(mops_solver_ipopt SOURCES ipopt/ipopt.cpp LIBRARIES PkgConfig::IPOPT)
