description: MOPS on pushing as the paper runs it - 1500 evaluations per attempt, 2 feedback rounds
plugin: mops
options:
  budget: 1500
  max_feedbacks: 2
