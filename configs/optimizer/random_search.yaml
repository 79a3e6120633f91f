description: The reference's random sampling (uniform in x0 +- 0.025; the budget is the method's)
plugin: random_search
options:
  sigma0: 0.025
  center: x0
