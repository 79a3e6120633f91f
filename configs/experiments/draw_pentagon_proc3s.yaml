# PRoC3S on the pentagon of the drawing domain, offline with a replayed LLM.
description: PRoC3S samples the pentagon (replayed LLM)
method: proc3s
seed: 1
defaults:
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
run:
  budget: 1000
  max_feedbacks: 2
optimizer:
  options:
    include_x0: false
