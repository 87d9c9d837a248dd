# Delta(phi) at half the dt: the 5 temperatures of phi = 0.815 at dt = 5e-4 (baoab).
tag: delta-dt
phi: [0.815]
dt: 5.0e-4
figure_runs: []
