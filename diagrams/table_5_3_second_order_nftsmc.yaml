description: "Table 5.3 (5.4.1): NFTSMC (5.4.1) with boundary layer on the disturbed double integrator (5.4.7)"
chapter: 5
duration: 3.0                # s: reaching ~0.3 s, then 2.7 s (8.6 periods of 0.1 sin 20t) of steady state
logging_period: 0.001        # s
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 0.001
experiment: !SecondOrderNftsmcStudy
  x_initial: [-0.05, 1.0]
  alpha: 0.63
  beta: 5.0
  p: 5
  q: 3
  k: 5.0                     # not in the thesis (notes)
  zeta: 0.1                  # disturbance bound
  eps: 0.01
