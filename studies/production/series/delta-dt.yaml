# Delta(phi) at half the dt: the 5 temperatures of phi = 0.815 at dt = 5e-4 (baoab).
tag: delta-dt
seeds: [1]                 # the packing of the sweep's seed 1 at 0.815, its reference
phi: [0.815]
dt: 5.0e-4
figure_runs: []
