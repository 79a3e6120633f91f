# CMA-ES vs hill climbing vs random sampling on the ellipsoid, 5 seeds each (15 runs).
description: Optimiser ablation on a test function
base: ../experiments/bbo_ellipsoid.yaml
mode: cross
seeds: [1, 2, 3, 4, 5]
axes:
  optimizer: [cmaes, hill_climbing, random_search]
  optimizer.options.sigma0: [1.0]
