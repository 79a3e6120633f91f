# PRoC3S on the star of the drawing domain, offline with a replayed LLM.
description: PRoC3S samples the star (replayed LLM)
method: proc3s
seed: 1
defaults:
  optimizer: random_search
  solver: aula
  simulator: kinematic
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/draw_star_proc3s.yaml
environment:
  plugin: draw
task:
  plugin: star
run:
  budget: 1000
  max_feedbacks: 2
optimizer:
  options:
    include_x0: false
