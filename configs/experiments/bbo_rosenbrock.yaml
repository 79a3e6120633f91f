# CMA-ES alone on the 10-D Rosenbrock function from x0 = 3·1, sigma0 = 1: the optimiser level of
# the framework, without an LLM or a robot (the case the peer comparison in benchmarks/ uses).
description: CMA-ES on 10-D Rosenbrock
defaults:
  method: bbo
  optimizer: cmaes
seed: 1
method:
  options:
    function: rosenbrock
    dimension: 10
    x0: 3.0
    target: 1.0e-8
    budget: 20000
optimizer:
  options:
    sigma0: 1.0
