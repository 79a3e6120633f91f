description: Probabilistic hill climbing with a fixed proposal N(x, sigma0^2) (Romeo & Sangiovanni-Vincentelli's form; annealed acceptance of worse moves, no step adaptation)
plugin: hill_climbing
options:
  mode: probabilistic
  sigma0: 0.01
  adapt_step: false
