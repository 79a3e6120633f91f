description: MOPS (the paper) — the optimiser tunes the program's constraint parameters; 1000 evaluations per attempt, 2 feedback rounds
plugin: mops
options:
  budget: 1000
  max_feedbacks: 2
