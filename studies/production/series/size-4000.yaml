# Finite size: phi = 0.815, T = 1.55 at N = 4000 (N = 1000 is the sweep's, 2000 series/size-2000).
tag: size-4000
n: 4000
phi: [0.815]
temperature: [1.55]
figure_runs: []
