# Method plugins: each runs one experiment with the framework's building blocks.
add_subdirectory(mops)
add_subdirectory(proc3s)
add_subdirectory(cap)
add_subdirectory(bbo)
