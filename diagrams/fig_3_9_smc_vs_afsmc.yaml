description: "Figs 3.9/3.10: control inputs of the adaptive SMC (sgn, chatters) vs the AFSMC (smooth), Permendur, disturbance D"
chapter: 3
duration: 0.5              # s: the chattering is visible in any window; 5e4 fixed steps per controller
logging_period: 0.0        # every step: the chattering is at the step rate
random_seed: 0
simulator:
  # Fixed-step explicit Euler at 10 µs for both controllers: each law is evaluated once per step and held
  # (a 100 kHz gradient update); stable for the AFSMC layer (h r̂/S_a = 1.5) and the observer. Error-
  # controlled integrators cannot step across the sgn switching surface (notes).
  integration_scheme: explicit_euler
  max_step_size: 1.0e-5
  use_error_control: false
  accuracy: 1.0e-4
experiment: !MicroRobotTracking
  material: permendur
  controller: !AdaptiveSmcConfig {}
  compare_with: [afsmc]
  disturbance: true
  gradient_limit: none
  steady_start: 0.2          # s: chattering measure after the reaching phase
