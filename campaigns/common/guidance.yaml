# Settings of the two guidance systems.
cpcs:
  cycle_s: 4.0                      # re-planning cycle of the cascade corrector
  law_period_s: 0.2                 # guidance laws at 5 Hz, in the closed loop and the predictor alike
  predictor_step_s: 0.2             # one step per law sample: the actuators ramp linearly between samples, so RK4 is exact-order
  qbar_level_pa: 12000.0            # first guess of the qbar level
  qbar_level_min_pa: 8500.0
  qbar_level_max_pa: 17000.0
  hac_final_radius_m: 4300.0        # first guess of the HAC final radius R_F
  hac_final_radius_min_m: 2000.0
  hac_final_radius_max_m: 8000.0
  hac_spiral_r2_m_per_rad2: 93.0    # Shuttle-sized HAC spiral
  speedbrake_nominal_deg: 20.0
  sensitivity_qbar_m_per_pa: 0.5416        # warm-start slopes from `taem sensitivity` (Section 5.1)
  sensitivity_speedbrake_m_per_deg: 93.48
  sensitivity_hac_radius_m_per_m: 1.585
  aero_correction: true             # in-flight aerodynamic correction, Eq. 42-45
  # Two additions to the paper (README, "The CPCS implementation"); false and 0.0 give the paper's scheme
  low_energy_stages: true           # short with every paper variable on its bound: terminal brake down, then HAC toward the ALI
  prefinal_length_min_m: 1000.0     # the shortest pre-final (minimum entry point) of that stage
  prefinal_gamma_blend: 0.5         # pre-final: gamma_ref half Eq. 21, half the ALI flight-path angle
shuttle:
  cycle_s: 1.0
