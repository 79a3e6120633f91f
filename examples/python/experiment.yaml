# MOPS draws an equilateral triangle scored by a task written in Python (triangle.py beside this
# file), with the LLM replayed from examples/triangle/replies.yaml:
#   build/bin/mops run examples/python/experiment.yaml
description: MOPS draws an equilateral triangle (a task written in Python, replayed LLM)
seed: 1
defaults:
  method: mops
  optimizer: cmaes
  solver: aula
  simulator: kinematic
llm:
  plugin: replay
  options:
    transcript: ../triangle/replies.yaml
environment:
  plugin: draw
task:
  plugin: python
  options:
    file: triangle.py
    environment: draw
method:
  options:
    budget: 600
    max_feedbacks: 1
