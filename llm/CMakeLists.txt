# LLM backend plugins (level 1).
add_subdirectory(replay)
add_subdirectory(openai)
