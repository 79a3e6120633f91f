# The paper's method comparison (Fig. 1 and 4) on the three drawing tasks: MOPS (CMA-ES over the
# program's constraint parameters) vs PRoC3S (uniform sampling of action parameters) vs
# Code-as-Policies (the program as written), 5 seeds, 1000 evaluations per attempt and up to 2
# feedback rounds (3 prompts), each with the replayed LLM programs of its method.
#
#   mops sweep configs/paper/method_comparison_draw.yaml --jobs 2
#   mops report sweeps/method_comparison_draw
description: MOPS vs PRoC3S vs CaP on drawing (5 seeds)
base: ../experiments/draw_star.yaml
seeds: [1, 2, 3, 4, 5]
# The budget (1000 evaluations per attempt) and the 2 feedback rounds are those of the method presets
# (configs/method/mops.yaml, proc3s.yaml); CaP has neither. Every MOPS and PRoC3S attempt spends its
# whole budget (`stop_at_target: false`), so a bar shows how low a method gets, not where it crossed
# the target; the feedback rounds still end at the first successful attempt.
groups:
  # one value per task and method: each method replays its own programs
  setting:
    - {task.plugin: star, method: mops, method.options.stop_at_target: false, optimizer: cmaes,
       llm.options.transcript: ../../assets/transcripts/draw_star_mops.yaml}
    - {task.plugin: star, method: proc3s, method.options.stop_at_target: false, optimizer: random_search, optimizer.options.include_x0: false,
       llm.options.transcript: ../../assets/transcripts/draw_star_proc3s.yaml}
    - {task.plugin: star, method: cap,
       llm.options.transcript: ../../assets/transcripts/draw_star_cap.yaml}
    - {task.plugin: pentagon, method: mops, method.options.stop_at_target: false, optimizer: cmaes,
       llm.options.transcript: ../../assets/transcripts/draw_pentagon_mops.yaml}
    - {task.plugin: pentagon, method: proc3s, method.options.stop_at_target: false, optimizer: random_search, optimizer.options.include_x0: false,
       llm.options.transcript: ../../assets/transcripts/draw_pentagon_proc3s.yaml}
    - {task.plugin: pentagon, method: cap,
       llm.options.transcript: ../../assets/transcripts/draw_pentagon_cap.yaml}
    - {task.plugin: hash, method: mops, method.options.stop_at_target: false, optimizer: cmaes,
       llm.options.transcript: ../../assets/transcripts/draw_hash_mops.yaml}
    - {task.plugin: hash, method: proc3s, method.options.stop_at_target: false, optimizer: random_search, optimizer.options.include_x0: false,
       llm.options.transcript: ../../assets/transcripts/draw_hash_proc3s.yaml}
    - {task.plugin: hash, method: cap,
       llm.options.transcript: ../../assets/transcripts/draw_hash_cap.yaml}
# What the report's tables and figures call each compared setting.
legends:
  "method=mops,optimizer=cmaes": "MOPS (CMA-ES)"
  "method=proc3s,optimizer=random_search": "PRoC3S"
  "method=cap": "CaP"
