# MOPS draws an equilateral triangle with the out-of-tree 'triangle' task. Presets come from the
# installed mops (share/mops/configs); the task's plugin from MOPS_PLUGIN_PATH.
description: MOPS draws an equilateral triangle (an out-of-tree task, replayed LLM)
seed: 1
defaults:
  method: mops
  optimizer: cmaes
  solver: aula
  simulator: kinematic
llm:
  plugin: replay
  options:
    transcript: replies.yaml
environment:
  plugin: draw
task:
  plugin: triangle
method:
  options:
    budget: 600
    max_feedbacks: 1
