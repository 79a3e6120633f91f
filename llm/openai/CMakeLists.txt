find_package(CURL REQUIRED)
mops_add_plugin(mops_llm_openai SOURCES openai.cpp response.cpp LIBRARIES CURL::libcurl nlohmann_json::nlohmann_json)
