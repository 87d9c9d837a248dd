# Diffusion reached: the sweep's phi = 0.800, seed 1, at four temperatures, run 20 times as long
# (6e4 time units), so that the run file's D window (the decade ending at a sixteenth of the run,
# 375 to 3750) lies past the crossover (local slope of <d^2> near 1 from 200 to 500 time units at
# 0.800). Tests the sweep's crossover-fit D against a diffusive D, and t_cross against t_xi.
# Its packing and calibrations are made as the sweep's (seed 1; calibration seed 1000); the
# campaign here copied the sweep's files into long/ (cp -p), so its runs have the sweep's Gamma.
tag: long
phi: [0.800]
temperature: [1.16, 1.35, 1.55, 2.08]
seeds: [1]
run_time:
  0.800: 60000
figure_runs: []
