# The stepper's dt checked near jamming before the sweep is trusted there: phi = 0.828,
# T = 1.16, 2 seeds at half the sweep's dt (the sweep's own runs at that point are the other half
# of the comparison: D and alpha_2 at dt = 1e-3 against 5e-4).
tag: dt-check
phi: [0.828]
temperature: [1.16]
dt: 5.0e-4
figure_runs: []
