# PRoC3S on the push_wall task, offline with a replayed LLM: 1500 samples per attempt.
description: PRoC3S samples pushes (push_wall, replayed LLM)
seed: 1
defaults:
  method: proc3s_push
  optimizer: random_search
  solver: aula
  simulator: mujoco
  environment: push_wall
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/push_wall_proc3s.yaml
task:
  plugin: push_wall
optimizer:
  options:
    include_x0: false
run:
  # Every trajectory solve starts cold. Warm starts (the default elsewhere) save about 8 % of a push
  # evaluation's solver time (the push is mostly simulation) and make a candidate's cost depend on the
  # candidates solved before it. Seeds 1-5 of the three tasks: 13 of 15 succeeded warm, 14 cold
  # (environments/push/README.md).
  warm_start: false
