description: CMA-ES as the paper runs it on pushing (sigma0 0.05)
plugin: cmaes
options:
  sigma0: 0.05
