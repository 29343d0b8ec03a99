description: "Figs 6.1-6.2: Example 1 states and controls, x(0) = 0.01, ζ = 0.01 sin 4πt, 20 s"
chapter: 6
duration: 20.0             # s: twice the thesis's 10 s: the printed HJB law (6.6.23) escapes at ≈ 17.8 s
logging_period: 0.005
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-8
  max_step_size: 0.01
experiment: !OptimalSmcExample
  example: 1
  x0: [0.01]
  disturbances:
    - {a: 0.01, b: 0.0, omega: 12.566370614359172}
