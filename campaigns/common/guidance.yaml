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
  sensitivity_qbar_m_per_pa: 0.5232        # warm-start slopes from `taem sensitivity` (Section 5.1)
  sensitivity_speedbrake_m_per_deg: 92.77
  sensitivity_hac_radius_m_per_m: 1.568
  aero_correction: true             # in-flight aerodynamic correction, Eq. 42-45
shuttle:
  cycle_s: 1.0
