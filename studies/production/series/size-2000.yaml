# Finite size: phi = 0.815, T = 1.55 at N = 2000 (N = 1000 is the sweep's, 4000 series/size-4000).
tag: size-2000
n: 2000
phi: [0.815]
temperature: [1.55]
figure_runs: []
