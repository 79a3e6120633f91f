description: CMA-ES as the paper runs it on drawing (pycma defaults, active covariance update, sigma0 0.01)
plugin: cmaes
options:
  sigma0: 0.01
