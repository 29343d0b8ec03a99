description: "WAM model check: MultibodyPlant (URDF) vs thesis Newton-Euler (Algorithm 1), thesis parameters"
chapter: 4
duration: 1.0              # unused (no simulation), required by the scenario format
logging_period: 0.001
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 0.001
experiment: !DynamicsComparison
  params: thesis
  samples: 200
  seed: 0
