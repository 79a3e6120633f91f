mops_add_plugin(mops_method_cap SOURCES cap.cpp)
