# Code-as-Policies on the push_line task, offline with a replayed LLM: the plan as written.
description: Code-as-Policies pushes (push_line, replayed LLM)
seed: 1
defaults:
  method: cap
  solver: aula
  simulator: mujoco
  environment: push
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/push_line_cap.yaml
task:
  plugin: push_line
