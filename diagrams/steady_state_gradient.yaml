description: "Eq. (3.4.2): steady vertical gradient of the AFSMC vs the apparent-weight force balance (with and without τ_m)"
chapter: 3
duration: 5.0              # s: steady state after 1 s
logging_period: 0.005
random_seed: 0
simulator:
  integration_scheme: implicit_euler
  accuracy: 1.0e-6
  max_step_size: 0.01
experiment: !MicroRobotSteadyGradient
  material: permendur
  steady_start: 1.0
  disturbance: true
  gradient_limit: none
