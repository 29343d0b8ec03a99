description: "Table 6.3, Figs 6.3-6.4: J1, J2 of SMC and optimal SMC, single-link manipulator (Example 2)"
chapter: 6
duration: 10.0             # s: the thesis's finite horizon of (6.6.33)-(6.6.34)
logging_period: 0.01
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-8
  max_step_size: 0.01
experiment: !OptimalSmcExample
  example: 2
  figure_case: 0           # a = 0.01, b = 0.02, the case of Figs 6.3-6.4
