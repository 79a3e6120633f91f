# The Slurm backend's test sweep: 4 quick Code-as-Policies runs (one program evaluation each); the
# two with `start: 5` fail when the replay LLM is built (its transcript has one reply), so the
# array has failed tasks and the afterany report must still run and list them.
base: ../../configs/experiments/draw_star_cap.yaml
seeds: [1, 2]
axes:
  llm.options.start: [0, 5]
