# PRoC3S on the star of the drawing domain, offline with a replayed LLM.
description: PRoC3S samples the star (replayed LLM)
seed: 1
defaults:
  method: proc3s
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
optimizer:
  options:
    include_x0: false
