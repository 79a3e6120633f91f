description: Augmented Lagrangian over Ceres (the paper's level-3 solver)
plugin: aula
options:
  tolerance: 1.0e-4
