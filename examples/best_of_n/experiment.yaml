# The best of 3 Code-as-Policies programs for the star, with the out-of-tree 'best_of_n' method.
# Presets come from the installed mops (share/mops/configs); the method's plugin from
# MOPS_PLUGIN_PATH.
description: Best of 3 LLM programs for the star, each evaluated once (an out-of-tree method, replayed LLM)
seed: 1
defaults:
  solver: aula
  simulator: kinematic
method:
  plugin: best_of_n
  options:
    n: 3
llm:
  plugin: replay
  options:
    transcript: replies.yaml
environment:
  plugin: draw
task:
  plugin: star
