# The granular gas of the seed's Eq. diff, D ~ sqrt(T / (m phi)) sigma_bar, against which the
# background damping competes (a free disk has D = T / (m gamma)): phi = 0.3 at 3 T, placed at
# random at phi_initial 0.25 and compressed to 0.3.
tag: gas
phi: [0.3]
temperature: [1.16, 1.55, 2.08]
run_time:
  0.3: 500
prepare_sets:
  prepare.phi_initial: 0.25
figure_runs: []
