mops_add_plugin(mops_method_bbo SOURCES bbo.cpp LIBRARIES nlohmann_json::nlohmann_json)
