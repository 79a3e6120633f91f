# PRoC3S on the pentagon of the drawing domain, offline with a replayed LLM.
description: PRoC3S samples the pentagon (replayed LLM)
seed: 1
defaults:
  method: proc3s
  optimizer: random_search
  solver: aula
  simulator: kinematic
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/draw_pentagon_proc3s.yaml
environment:
  plugin: draw
task:
  plugin: pentagon
optimizer:
  options:
    include_x0: false
