# The production sweep D(phi, T) (README "Sweeps: Snakemake on local cores or SLURM").
# Every length is in time units (steps = time / dt) unless it says steps.
scene: studies/scenes/agitated.toml   # base scene, relative to the repository root
n: 1000                               # system.n
phi: [0.70, 0.74, 0.77, 0.79, 0.80]   # system.phi; below our phi_J = 0.821 (README "Jamming point")
temperature: [1.16, 1.5, 2.08]        # target T of the calibrations
seeds: [1, 2, 3]                      # run.seed: a packing and kicks per seed
stepper: verlet                       # integrator.stepper (README "Sensitivity study": verlet at
dt: 2.0e-3                            # dt = 2e-3 is within 2 sigma of the reference in D)
equilibrate_time: 20                  # run.equilibrate, unmeasured, at the frozen Gamma
run_time:                             # run.steps per phi: the slower the closer to phi_J
  0.70: 1600
  0.74: 3200
  0.77: 8000
  0.79: 16000
  0.80: 32000
checkpoint_time: 200                  # run.checkpoint_every (a killed run loses at most this)
calibration:                          # once per (phi, T), on the packing of the first seed
  seed: 1000                          # run.seed of the calibration's kicks
  steps: 2000                         # run.steps of its short production (T checked there)
  keys:                               # agitation.* keys of the calibration
    calibration_tolerance: 0.02
    calibration_warmup: 20000
run_sets:                             # every run: observers the sweep does not read, off
  pdf.every: 0
  traces.every: 0
  fields.intervals: []
nice: 10                              # nice level of every job
