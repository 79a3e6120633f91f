# MOPS on the push_line task, offline: the LLM is replayed from a transcript shipped with the
# project, CMA-ES (sigma0 0.05, as the paper on pushing) tunes the program's parameters over 1500
# evaluations per attempt, aula solves every push, MuJoCo plays it with the blocks in contact, and
# the task scores where they went.
description: MOPS pushes (push_line, replayed LLM)
seed: 1
defaults:
  method: mops_push
  optimizer: cmaes_push
  solver: aula
  simulator: mujoco
  environment: push
llm:
  plugin: replay
  options:
    transcript: ../../assets/transcripts/push_line_mops.yaml
task:
  plugin: push_line
run:
  # Every trajectory solve starts cold. Warm starts (the default elsewhere) save about 8 % of a push
  # evaluation's solver time (the push is mostly simulation) and make a candidate's cost depend on the
  # candidates solved before it. Seeds 1-5 of the three tasks: 13 of 15 succeeded warm, 14 cold
  # (environments/push/README.md).
  warm_start: false
  # With a validation simulator (run.validate.simulator), the top candidates are validated every 3
  # generations too, so that a screen which misranks them is left early (run.validate.fallback_after).
  validate: {every: 3}
