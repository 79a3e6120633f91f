# MOPS on the star of the drawing domain, offline: the LLM is replayed from a transcript shipped
# with the project, CMA-ES tunes the program's parameters, aula solves every candidate's motion,
# the kinematic simulator extracts the ink the camera sees, and the star task scores it.
description: MOPS draws a five-pointed star (replayed LLM)
seed: 1
defaults:
  method: mops
  optimizer: cmaes
  solver: aula
  simulator: kinematic
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/draw_star_mops.yaml
environment:
  plugin: draw
task:
  plugin: star
