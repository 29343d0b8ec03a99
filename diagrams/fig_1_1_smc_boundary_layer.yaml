description: "Figs 1.1-1.2 variant: SMC (1.1.5) with the boundary layer s/(|s|+0.01), M = 5: chattering removed"
chapter: 1
duration: 5.0                # s, as fig_1_1_smc_sgn.yaml
logging_period: 0.0
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 0.001
experiment: !FirstOrderSmcExample
  switching: boundary_layer
  c: 1.0
  M: 5.0
  eps: 0.01
  x_initial: [1.0, 0.0]
  control_period: 0.001
