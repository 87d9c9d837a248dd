# Preparation dependence above the athermal phi_J (0.821): phi = 0.828, T = 1.16, compressed
# fast (steps of 0.01 to phi_fine = 0.8, then 0.004) instead of the quasistatic 1e-3.
tag: fast-compression
phi: [0.828]
temperature: [1.16]
prepare_sets:
  prepare.phi_fine: 0.8
  prepare.dphi: 0.004
figure_runs: []
