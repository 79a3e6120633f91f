# Code-as-Policies on the push_circle task, offline with a replayed LLM: the plan as written.
description: Code-as-Policies pushes (push_circle, replayed LLM)
seed: 1
defaults:
  method: cap
  solver: aula
  simulator: mujoco
  environment: push
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/push_circle_cap.yaml
task:
  plugin: push_circle
