description: PRoC3S — samples the program's parameter domain; 1000 evaluations per attempt, 2 feedback rounds
plugin: proc3s
options:
  budget: 1000
  max_feedbacks: 2
