# A second build checked against the first before the campaign continues on it (issue item 2:
# one state point rerun on both revisions agrees within errors): phi = 0.800, T = 1.55, seed 1,
# as in the sweep. analyse.py compares this extract with the sweep's of the other revision
# (results/revision_check.md).
tag: revision-check
phi: [0.800]
temperature: [1.55]
seeds: [1]
figure_runs: []
