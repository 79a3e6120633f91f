# The paper's feedback ablation (Fig. 6) on the three drawing tasks: MOPS with 0, 1 or 2 rounds of
# LLM feedback (1, 2 or 3 prompts), 5 seeds, 1000 evaluations per attempt. Each seed of a task replays
# its own transcript of a pool (assets/transcripts/pool/draw_<task>_<seed>.yaml), so that the rounds
# show the spread the paper discusses: seed 1's first program is right, seed 2's has the task's
# recorded flaw (assets/transcripts/draw_<task>_mops.yaml), seed 3's raises, seed 4 needs two rounds
# (no code, then the flaw, then the fix), seed 5's starts off the board. `mops report` gives the
# best cost and normalised performance per round count, and a "Success by feedback round" table read
# from the runs' attempts, in which the 2-round runs alone give what the 0- and 1-round groups give
# (configs/paper/feedback_push.yaml relies on that).
#
#   mops sweep configs/paper/feedback_draw.yaml --jobs 2
#   mops report sweeps/feedback_draw
description: MOPS with 0, 1 and 2 feedback rounds on drawing (5 seeds, one pooled transcript each)
base: ../experiments/draw_star.yaml
overrides:
  method.options.budget: 1000
  # Every attempt spends its budget in full; the rounds still end at the first successful attempt.
  method.options.stop_at_target: false
groups:
  # A task and a seed with that seed's transcript of the pool.
  run:
    - {task.plugin: star, seed: 1, llm.options.transcript: ../../assets/transcripts/pool/draw_star_1.yaml}
    - {task.plugin: star, seed: 2, llm.options.transcript: ../../assets/transcripts/pool/draw_star_2.yaml}
    - {task.plugin: star, seed: 3, llm.options.transcript: ../../assets/transcripts/pool/draw_star_3.yaml}
    - {task.plugin: star, seed: 4, llm.options.transcript: ../../assets/transcripts/pool/draw_star_4.yaml}
    - {task.plugin: star, seed: 5, llm.options.transcript: ../../assets/transcripts/pool/draw_star_5.yaml}
    - {task.plugin: pentagon, seed: 1, llm.options.transcript: ../../assets/transcripts/pool/draw_pentagon_1.yaml}
    - {task.plugin: pentagon, seed: 2, llm.options.transcript: ../../assets/transcripts/pool/draw_pentagon_2.yaml}
    - {task.plugin: pentagon, seed: 3, llm.options.transcript: ../../assets/transcripts/pool/draw_pentagon_3.yaml}
    - {task.plugin: pentagon, seed: 4, llm.options.transcript: ../../assets/transcripts/pool/draw_pentagon_4.yaml}
    - {task.plugin: pentagon, seed: 5, llm.options.transcript: ../../assets/transcripts/pool/draw_pentagon_5.yaml}
    - {task.plugin: hash, seed: 1, llm.options.transcript: ../../assets/transcripts/pool/draw_hash_1.yaml}
    - {task.plugin: hash, seed: 2, llm.options.transcript: ../../assets/transcripts/pool/draw_hash_2.yaml}
    - {task.plugin: hash, seed: 3, llm.options.transcript: ../../assets/transcripts/pool/draw_hash_3.yaml}
    - {task.plugin: hash, seed: 4, llm.options.transcript: ../../assets/transcripts/pool/draw_hash_4.yaml}
    - {task.plugin: hash, seed: 5, llm.options.transcript: ../../assets/transcripts/pool/draw_hash_5.yaml}
axes:
  method.options.max_feedbacks: [0, 1, 2]
# What the report's tables and figures call each compared setting.
legends:
  "method.options.max_feedbacks=0": "0 feedback rounds"
  "method.options.max_feedbacks=1": "1 feedback round"
  "method.options.max_feedbacks=2": "2 feedback rounds"
