description: The reference release's deterministic coordinate pattern search (step 0.05, halved after a failed sweep)
plugin: hill_climbing
options:
  mode: pattern
  sigma0: 0.05
