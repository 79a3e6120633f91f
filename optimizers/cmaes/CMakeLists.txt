mops_add_plugin(mops_optimizer_cmaes SOURCES cmaes.cpp LIBRARIES Eigen3::Eigen)
