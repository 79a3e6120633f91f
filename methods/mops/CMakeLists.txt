mops_add_plugin(mops_method_mops SOURCES mops.cpp)
