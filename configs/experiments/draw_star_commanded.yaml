# The reference's own setting: strokes are the actions' commanded endpoints (§1.6) and success is a
# cost below 0.02. Useful to compare with the reference's numbers; the executed setting
# (draw_star.yaml) scores what the robot really drew.
description: MOPS draws a star, scored on commanded strokes with the reference's 0.02 target
seed: 1
defaults:
  method: mops
  optimizer: cmaes
  solver: aula
  simulator: kinematic
  environment: draw_commanded
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/draw_star_mops.yaml
task:
  plugin: star
  options:
    target: 0.02
