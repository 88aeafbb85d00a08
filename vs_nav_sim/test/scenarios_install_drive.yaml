# The install-space check's drive (install_space.test, tools/install_check.sh): the thesis
# world, the robot 1.6 m before the goal with the poster in view, past the boxes; every
# installed piece (the simulator, the four nodelets, the scripts) runs, in a short run.
world: ../worlds/thesis_experiment.yaml
start: [3.4, -0.3, 5.0]
goal: [5.0, 0.0, 0.0]
runs: 1
timeout_s: 120
