# The suite's reduced sweep (tests/cli_workflow_local.sh, tests/cli_workflow_slurm.sh): the
# keys of config.yaml at a size that runs in well under a minute on 2 cores.
scene: studies/scenes/agitated.toml
n: 64
phi: [0.70, 0.75]
temperature: [1.16, 2.08]
seeds: [1, 2]
stepper: verlet
dt: 2.0e-3
equilibrate_time: 2
run_time:            # phi 0.75 runs long enough (about 5 s) for the tests to interrupt one
  0.70: 200
  0.75: 600
checkpoint_time: 20
calibration:
  seed: 1000
  steps: 1000
  keys:
    calibration_tolerance: 0.05
    calibration_block: 1000
    calibration_warmup: 2000
run_sets:
  run.observers: [thermo, displacement]
nice: 10
