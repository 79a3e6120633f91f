# Black-box optimiser plugins (level 2).
add_subdirectory(cmaes)
add_subdirectory(hill_climbing)
add_subdirectory(random_search)
