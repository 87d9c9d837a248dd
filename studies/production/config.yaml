# The production study (issue "The production study"; README "Production study"): the seed's
# phi x T sweep near jamming at N = 1000. Every length is in time units (steps = time / dt)
# unless it says steps. Other series (the dt and stepper checks, finite size, the gas, the
# preparation rate) are overlays: --configfile config.yaml series/NAME.yaml (later files
# override the keys they give).
tag: sweep                            # series name, written into every extract
results: extracts                     # where the extracts go (campaign: the repository's results/)
scene: studies/scenes/agitated.toml   # base scene, relative to the repository root
n: 1000                               # system.n
phi: [0.800, 0.805, 0.810, 0.815, 0.820, 0.824, 0.828, 0.832]  # brackets the athermal phi_J 0.821
temperature: [1.16, 1.35, 1.55, 1.80, 2.08]                    # target T of the calibrations
seeds: [1, 2]                         # run.seed: a packing and kicks per seed
stepper: baoab                        # README "Convergence study": T, P, z within errors at
dt: 1.0e-3                            # phi = 0.80, dt = 1e-3 (checked near jamming: series/dt-check)
equilibrate_time: 200                 # run.equilibrate, unmeasured, at the frozen Gamma
run_time:                             # production per phi: the slower the closer to phi_J; a
  0.800: 3000                         # run found not diffusive is extended by raising its entry
  0.805: 3000                         # (the rerun job resumes from the kept checkpoint)
  0.810: 4000
  0.815: 5000
  0.820: 6000
  0.824: 8000
  0.828: 10000
  0.832: 10000
checkpoint_time: 500                  # run.checkpoint_every (a killed run loses at most this)
calibration:                          # once per (phi, T), on the packing of the first seed
  seed: 1000                          # run.seed of the calibration's kicks
  steps: 2000                         # run.steps of its short production (T checked there)
  keys:                               # agitation.* keys of the calibration
    calibration_tolerance: 0.02
run_sets:                             # every run: the observers of the analysis
  traces.every: 1000                  # 50 traces every time unit
  fields.intervals: [1000, 3200, 10000, 32000, 100000, 320000, 1000000, 3200000, 10000000]
figure_runs:                          # extracts keeping fields and traces (the seed's Figs. 1-3)
  - [0.820, 1.16, 1]
  - [0.832, 1.16, 1]
nice: 10                              # nice level of every job
