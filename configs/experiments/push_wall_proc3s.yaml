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
