description: PRoC3S on pushing as the paper runs it - 1500 samples per attempt, 2 feedback rounds
plugin: proc3s
options:
  budget: 1500
  max_feedbacks: 2
