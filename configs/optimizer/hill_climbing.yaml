description: The paper's probabilistic hill climbing (step adaptation, annealed acceptance of worse moves)
plugin: hill_climbing
options:
  mode: probabilistic
  sigma0: 0.01
