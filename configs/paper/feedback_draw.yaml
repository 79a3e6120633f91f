# The paper's feedback ablation (Fig. 6) on the three drawing tasks: MOPS with 0, 1 or 2 rounds of
# LLM feedback (1, 2 or 3 prompts), 5 seeds, 1000 evaluations per attempt, the replayed programs
# of each task. `mops report` gives the best cost and normalised performance per round count.
#
#   mops sweep configs/paper/feedback_draw.yaml --jobs 2
#   mops report sweeps/feedback_draw
description: MOPS with 0, 1 and 2 feedback rounds on drawing (5 seeds)
base: ../experiments/draw_star.yaml
seeds: [1, 2, 3, 4, 5]
overrides:
  method.options.budget: 1000
groups:
  task:
    - {task.plugin: star, llm.options.transcript: ../../assets/transcripts/draw_star_mops.yaml}
    - {task.plugin: pentagon, llm.options.transcript: ../../assets/transcripts/draw_pentagon_mops.yaml}
    - {task.plugin: hash, llm.options.transcript: ../../assets/transcripts/draw_hash_mops.yaml}
axes:
  method.options.max_feedbacks: [0, 1, 2]
# What the report's tables and figures call each compared setting.
legends:
  "method.options.max_feedbacks=0": "0 feedback rounds"
  "method.options.max_feedbacks=1": "1 feedback round"
  "method.options.max_feedbacks=2": "2 feedback rounds"
