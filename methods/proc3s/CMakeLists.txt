mops_add_plugin(mops_method_proc3s SOURCES proc3s.cpp)
