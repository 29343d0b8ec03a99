description: "Figs 3.3-3.8, 3.10: AFSMC tracking the vessel's centre line, Permendur, disturbance D, vs adaptive backstepping (Fig 3.4)"
chapter: 3
duration: 5.0              # s: errors settle within 0.5 s (as in the thesis); five flow pulses (1 Hz) for the means
logging_period: 0.005      # s
random_seed: 0
simulator:
  # Implicit Euler with error control: the fuzzy boundary layer (r̂/S_a = 1.5e5 1/s) and the observer
  # (poles -845, -15155 1/s) are stiff; radau3 stalled at kinks of the piecewise-linear law, explicit
  # RK3 needs ~17 µs steps (docs/thesis_notes.md (micro-robot)).
  integration_scheme: implicit_euler
  accuracy: 1.0e-6
  max_step_size: 0.01
experiment: !MicroRobotTracking
  material: permendur
  controller: !AfsmcConfig {}
  compare_with: [backstepping]
  disturbance: true          # D = (0.01 sin 4πt, 0.01 cos 4πt) m/s²
  gradient_limit: scaling    # (3.4.1) at 80 mT/m
  observer: true
  # Reference (ours: the thesis says only "the centre line"): x_d = 1 mm + 10 mm/s t along the nominal
  # centre line of a mildly curved vessel (lower wall 0.2 mm sin(2π x / 0.1 m)).
  reference: {speed: 0.01, start_x: 0.001, offset: 0.0}
  permittivity_initial_error: 0.3
  # AFSMC runs as SymbolicVectorSystems (C++ evaluation, same trajectory as the Python systems to round-off,
  # tests/test_microrobot_symbolic.py; ~1.7x faster); the backstepping stays Python
  implementation: symbolic
