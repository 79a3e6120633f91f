# PRoC3S on the push_circle task, offline with a replayed LLM: 1500 samples per attempt.
description: PRoC3S samples pushes (push_circle, replayed LLM)
seed: 1
defaults:
  method: proc3s_push
  optimizer: random_search
  solver: aula
  simulator: mujoco
  environment: push
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/push_circle_proc3s.yaml
task:
  plugin: push_circle
optimizer:
  options:
    include_x0: false
