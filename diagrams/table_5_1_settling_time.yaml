description: "Table 5.1 + Table 5.2 plot: NFTSM settling time, series formula vs closed form vs simulation, and NTSM"
chapter: 5
duration: 1.0                # s; unused: each row simulates (5.3.3) until |x1| = 1e-6 (witness), at most 3 t1 + 1 s
logging_period: 0.005        # s (response plots only; the settling time comes from the witness, not the log)
random_seed: 0
simulator:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-8           # witness localisation and integration error well below the 4-digit table
  max_step_size: 0.01
  use_error_control: true
experiment: !SettlingTimeStudy
  x1_initial: [5.0, 7.5, 10.0, -2.0, -4.0, -8.0]
  p: 5
  q: 3
  beta: 5.0
  series_terms: [3, 10, 50]
  tolerance: 1.0e-6
