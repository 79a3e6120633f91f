# CAP on the hash of the drawing domain, offline with a replayed LLM.
description: Code-as-Policies draws the hash (replayed LLM)
seed: 1
defaults:
  method: cap
  solver: aula
  simulator: kinematic
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/draw_hash_cap.yaml
environment:
  plugin: draw
task:
  plugin: hash
