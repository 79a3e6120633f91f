# Domains: each environment folder holds its SDK (sdk/), the environment plugin, its tasks and prompts.
add_subdirectory(draw)
add_subdirectory(push)
