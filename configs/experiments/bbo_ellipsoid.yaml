# The base of the optimiser ablation on a test function (configs/sweeps/bbo_optimizers.yaml):
# 10-D ellipsoid (condition 1e6), fixed budget, final value compared across optimisers.
description: An optimiser on the 10-D ellipsoid with a fixed budget
defaults:
  optimizer: cmaes
method: bbo
seed: 1
run:
  budget: 3000
benchmark:
  function: ellipsoid
  dimension: 10
  x0: 3.0
optimizer:
  options:
    sigma0: 1.0
