# Optimiser (level 2) and trajectory solver (level 3) plugins.
