# The paper's feedback ablation (Fig. 6) on the three pushing tasks, where the paper draws its evidence
# (A.3): MOPS with 0, 1 or 2 rounds of LLM feedback (1, 2 or 3 prompts), 5 seeds, CMA-ES (sigma0 0.05),
# 1500 evaluations per attempt, each spent in full (`stop_at_target: false`; the rounds still end at
# the first successful attempt). Each seed of a task replays its own transcript of a pool
# (assets/transcripts/pool/push_<task>_<seed>.yaml): seed 1's first program is right, seed 2's has
# the task's flaw (assets/transcripts/push_<task>_mops.yaml), seed 3's raises, seed 4 needs two rounds
# (no code, then the flaw), seed 5's pushes the wrong way. Unlike drawing, a right program does not
# always reach the target within one attempt, so the rounds' spread is not the pool's alone.
#
# Every run is allowed 2 feedback rounds and the report's "Success by feedback round" table reads
# rounds 0, 1 and 2 from its attempts: a run allowed fewer rounds makes the same first attempts (same
# seed, same replies), as configs/paper/feedback_draw.yaml shows by running all three (its 0- and
# 1-round groups equal the 2-round runs' first attempts in all 15 runs). That is a third of the
# compute of running each round count.
#
#   mops sweep configs/paper/feedback_push.yaml --jobs 2
#   mops report sweeps/feedback_push
description: MOPS with up to 2 feedback rounds on pushing, success read per round (5 seeds, one pooled transcript each)
base: ../experiments/push_line.yaml
overrides:
  method.options.max_feedbacks: 2
  method.options.stop_at_target: false
groups:
  # A task and a seed with that seed's transcript of the pool.
  run:
    - {task.plugin: push_line, environment: push, seed: 1, llm.options.transcript: ../../assets/transcripts/pool/push_line_1.yaml}
    - {task.plugin: push_line, environment: push, seed: 2, llm.options.transcript: ../../assets/transcripts/pool/push_line_2.yaml}
    - {task.plugin: push_line, environment: push, seed: 3, llm.options.transcript: ../../assets/transcripts/pool/push_line_3.yaml}
    - {task.plugin: push_line, environment: push, seed: 4, llm.options.transcript: ../../assets/transcripts/pool/push_line_4.yaml}
    - {task.plugin: push_line, environment: push, seed: 5, llm.options.transcript: ../../assets/transcripts/pool/push_line_5.yaml}
    - {task.plugin: push_circle, environment: push, seed: 1, llm.options.transcript: ../../assets/transcripts/pool/push_circle_1.yaml}
    - {task.plugin: push_circle, environment: push, seed: 2, llm.options.transcript: ../../assets/transcripts/pool/push_circle_2.yaml}
    - {task.plugin: push_circle, environment: push, seed: 3, llm.options.transcript: ../../assets/transcripts/pool/push_circle_3.yaml}
    - {task.plugin: push_circle, environment: push, seed: 4, llm.options.transcript: ../../assets/transcripts/pool/push_circle_4.yaml}
    - {task.plugin: push_circle, environment: push, seed: 5, llm.options.transcript: ../../assets/transcripts/pool/push_circle_5.yaml}
    - {task.plugin: push_wall, environment: push_wall, seed: 1, llm.options.transcript: ../../assets/transcripts/pool/push_wall_1.yaml}
    - {task.plugin: push_wall, environment: push_wall, seed: 2, llm.options.transcript: ../../assets/transcripts/pool/push_wall_2.yaml}
    - {task.plugin: push_wall, environment: push_wall, seed: 3, llm.options.transcript: ../../assets/transcripts/pool/push_wall_3.yaml}
    - {task.plugin: push_wall, environment: push_wall, seed: 4, llm.options.transcript: ../../assets/transcripts/pool/push_wall_4.yaml}
    - {task.plugin: push_wall, environment: push_wall, seed: 5, llm.options.transcript: ../../assets/transcripts/pool/push_wall_5.yaml}
