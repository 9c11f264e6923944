# Settings of `taem optimize` for the feasibility check of the 3-sigma aerodynamic corner case
# (C_L -15 %, C_D +15 %, density +10 %): does any trajectory reach the ALI within the constraints?
#   taem optimize campaigns/nominal.yaml --settings campaigns/optimize_aero_corner.yaml --out DIR
kind: optimize
cl_factor: 0.85
cd_factor: 1.15
density_factor: 1.10
speedbrake: optimized        # the speedbrake may close (range-extending), as the CPCS cascade does
weight_qbar_per_kpa2: 0.0    # no qbar tracking term: the CPCS reference is the nominal vehicle's
