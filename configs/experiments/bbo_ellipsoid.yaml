# The base of the optimiser ablation on a test function (configs/sweeps/bbo_optimizers.yaml):
# 10-D ellipsoid (condition 1e6), fixed budget, final value compared across optimisers.
description: An optimiser on the 10-D ellipsoid with a fixed budget
defaults:
  method: bbo
  optimizer: cmaes
seed: 1
method:
  options:
    function: ellipsoid
    dimension: 10
    x0: 3.0
    budget: 3000
optimizer:
  options:
    sigma0: 1.0
