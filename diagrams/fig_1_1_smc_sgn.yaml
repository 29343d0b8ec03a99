description: "Figs 1.1-1.2: SMC (1.1.5) with sgn, M = 5, on (1.1.1): phase portrait, control, chattering band 2M"
chapter: 1
duration: 5.0                # s: reaching 0.2 s, then ~5 time constants 1/c of sliding
logging_period: 0.0          # every step (the sampled u switches every 1 ms)
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 0.001
experiment: !FirstOrderSmcExample
  switching: sgn
  c: 1.0
  M: 5.0
  x_initial: [1.0, 0.0]
  control_period: 0.001
