# Fault benchmark (issue 22, docs/results.md "Faults"): the thesis experiment with the stereo pair silent for 2 s, 8 s into the run.
# ./vsnav bench nav vs_nav_sim/scenarios/faults --out results/nav_faults
description: the stereo pair silent for 2 s, 8 s into the run
world: ../../worlds/thesis_experiment.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 3
timeout_s: 180
randomize:
  start: {dx: 0.2, dy: 0.2, dyaw_deg: 8}
  obstacles: [{index: 0, dx: 0.2, dy: 0.15}]
faults: [stereo:silent@8+2]
