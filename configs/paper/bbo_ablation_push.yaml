# The paper's optimiser ablation (Fig. 5 and 7) on the three pushing tasks: CMA-ES (sigma0 0.05) vs
# hill climbing vs random sampling, 5 seeds, 1500 evaluations per run; every run replays the same
# program per task (the transcript's corrected second reply, `start: 1`) with no feedback round and
# spends its whole budget (see bbo_ablation_draw.yaml).
#
#   mops sweep configs/paper/bbo_ablation_push.yaml --jobs 1
#   mops report sweeps/bbo_ablation_push
description: BBO ablation on pushing (CMA-ES, hill climbing, random sampling; 5 seeds)
base: ../experiments/push_line.yaml
seeds: [1, 2, 3, 4, 5]
overrides:
  method.options.budget: 1500
  method.options.max_feedbacks: 0
  method.options.stop_at_target: false
  llm.options.start: 1
groups:
  optimizer:
    - {optimizer: cmaes_push}
    - {optimizer: hill_climbing}
    - {optimizer: random_search}
    - {optimizer: hill_climbing_reference, seeds: [1]}  # deterministic: every seed gives this run
    - {optimizer: hill_climbing_fixed}
  task:
    - {task.plugin: push_line, environment: push, llm.options.transcript: ../../assets/transcripts/push_line_mops.yaml}
    - {task.plugin: push_circle, environment: push, llm.options.transcript: ../../assets/transcripts/push_circle_mops.yaml}
    - {task.plugin: push_wall, environment: push_wall, llm.options.transcript: ../../assets/transcripts/push_wall_mops.yaml}
# What the report's tables and figures call each compared setting.
legends:
  "optimizer=cmaes_push": "CMA-ES"
  "optimizer=hill_climbing": "Hill climbing (probabilistic, 1/5th rule)"
  "optimizer=random_search": "Random sampling"
  "optimizer=hill_climbing_reference": "Hill climbing (the authors' pattern search)"
  "optimizer=hill_climbing_fixed": "Hill climbing (probabilistic, fixed proposal)"
