# The paper's method comparison (Fig. 4) on the three pushing tasks: MOPS (CMA-ES, sigma0 0.05, over
# the program's parameters) vs PRoC3S (uniform sampling of the program's domain) vs Code-as-Policies
# (the program as written), 5 seeds, 1500 evaluations per attempt and up to 2 feedback rounds, each
# with the replayed programs of its method, every push played on MuJoCo. Every MOPS and PRoC3S attempt
# spends its whole budget (`stop_at_target: false`); the feedback rounds still end at the first
# successful attempt.
#
#   mops sweep configs/paper/method_comparison_push.yaml --jobs 1
#   mops report sweeps/method_comparison_push
description: MOPS vs PRoC3S vs CaP on pushing (5 seeds)
base: ../experiments/push_line.yaml
seeds: [1, 2, 3, 4, 5]
groups:
  setting:
    - {task.plugin: push_line, environment: push, method: mops_push, method.options.stop_at_target: false, optimizer: cmaes_push,
       llm.options.transcript: ../../assets/transcripts/push_line_mops.yaml}
    - {task.plugin: push_line, environment: push, method: proc3s_push, method.options.stop_at_target: false, optimizer: random_search,
       optimizer.options.include_x0: false, llm.options.transcript: ../../assets/transcripts/push_line_proc3s.yaml}
    - {task.plugin: push_line, environment: push, method: cap,
       llm.options.transcript: ../../assets/transcripts/push_line_cap.yaml}
    - {task.plugin: push_circle, environment: push, method: mops_push, method.options.stop_at_target: false, optimizer: cmaes_push,
       llm.options.transcript: ../../assets/transcripts/push_circle_mops.yaml}
    - {task.plugin: push_circle, environment: push, method: proc3s_push, method.options.stop_at_target: false, optimizer: random_search,
       optimizer.options.include_x0: false, llm.options.transcript: ../../assets/transcripts/push_circle_proc3s.yaml}
    - {task.plugin: push_circle, environment: push, method: cap,
       llm.options.transcript: ../../assets/transcripts/push_circle_cap.yaml}
    - {task.plugin: push_wall, environment: push_wall, method: mops_push, method.options.stop_at_target: false, optimizer: cmaes_push,
       llm.options.transcript: ../../assets/transcripts/push_wall_mops.yaml}
    - {task.plugin: push_wall, environment: push_wall, method: proc3s_push, method.options.stop_at_target: false, optimizer: random_search,
       optimizer.options.include_x0: false, llm.options.transcript: ../../assets/transcripts/push_wall_proc3s.yaml}
    - {task.plugin: push_wall, environment: push_wall, method: cap,
       llm.options.transcript: ../../assets/transcripts/push_wall_cap.yaml}
# What the report's tables and figures call each compared setting.
legends:
  "method=mops_push,optimizer=cmaes_push": "MOPS (CMA-ES)"
  "method=proc3s_push,optimizer=random_search": "PRoC3S"
  "method=cap": "CaP"
