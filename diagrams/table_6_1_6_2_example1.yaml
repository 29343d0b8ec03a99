description: "Tables 6.1-6.2: J1, J2 of SMC, optimal SMC and HJB control, Example 1, five disturbances"
chapter: 6
duration: 10.0             # s: the thesis's finite horizon of (6.6.24)-(6.6.25)
logging_period: 0.01
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-8
  max_step_size: 0.01
experiment: !OptimalSmcExample
  example: 1
