pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
mops_add_plugin(mops_solver_ipopt SOURCES ipopt.cpp LIBRARIES PkgConfig::IPOPT)
