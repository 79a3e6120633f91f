# LLM backend plugins.
find_package(CURL REQUIRED)
mops_add_plugin(mops_llm_replay SOURCES replay/replay.cpp)
mops_add_plugin(mops_llm_openai SOURCES openai/openai.cpp LIBRARIES CURL::libcurl nlohmann_json::nlohmann_json)
