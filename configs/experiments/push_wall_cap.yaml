# Code-as-Policies on the push_wall task, offline with a replayed LLM: the plan as written.
description: Code-as-Policies pushes (push_wall, replayed LLM)
seed: 1
defaults:
  method: cap
  solver: aula
  simulator: mujoco
  environment: push_wall
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/push_wall_cap.yaml
task:
  plugin: push_wall
