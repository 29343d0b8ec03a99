description: "(5.2.4): the conventional TSM law blows up as x1 -> 0 with x2 != 0 (detected, reported); NFTSM from the same state stays bounded"
chapter: 5
duration: 1.0                # s: the TSM singularity occurs at ~0.012 s; the NFTSM comparison runs the full second
logging_period: 0.0005       # s
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 0.001
experiment: !TsmSingularityStudy
  x_initial: [-0.01, 1.0]
  beta: 5.0
  p: 5
  q: 3
  gain: 5.1
  eps: 0.01
  control_bound: 10000.0
  compare_nftsm: true
