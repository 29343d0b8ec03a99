description: "Table 6.5 figures: optimal SMC tracking on the simplified micro-robot model (§6.7)"
chapter: 6
duration: 10.0             # s: 4.4 periods of the reference (5.5/2 rad/s); errors settle within it
logging_period: 0.005
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 0.01
experiment: !OptimalSmcTracking {}
