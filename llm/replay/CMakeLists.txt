mops_add_plugin(mops_llm_replay SOURCES replay.cpp)
