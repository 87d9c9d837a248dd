# Delta(phi) with a second stepper: the 5 temperatures of phi = 0.815 with verlet at dt = 1e-3.
tag: delta-stepper
seeds: [1]                 # the packing of the sweep's seed 1 at 0.815, its reference
phi: [0.815]
stepper: verlet
figure_runs: []
