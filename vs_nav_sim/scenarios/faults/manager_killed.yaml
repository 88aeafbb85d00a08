# Fault benchmark (issue 22, docs/results.md "Faults"): vs_nav's nodelet manager killed (SIGKILL,
# as a crash) 10 s into the thesis experiment, while the robot drives. Nothing of vs_nav is left
# to stop the robot: the base must, on its own cmd_vel watchdog (the simulator's cmd_timeout,
# 0.5 s; docs/robot.md "Safety" for a real base). Success: the robot stands still within 1.5 s
# of the kill (the watchdog's 0.5 s, then braking from 0.4 m/s at 1 m/s^2), without a collision.
# ./vsnav bench nav vs_nav_sim/scenarios/faults --out results/nav_faults
description: the nodelet manager killed 10 s into the run; the base's watchdog stops the robot
world: ../../worlds/thesis_experiment.yaml
start: [0.0, 0.0, 0.0]
goal: [5.0, 0.0, 0.0]
runs: 3
timeout_s: 60
randomize:
  start: {dx: 0.2, dy: 0.2, dyaw_deg: 8}
  obstacles: [{index: 0, dx: 0.2, dy: 0.15}]
faults: [manager:kill@10]
expect_stop_within_s: 1.5
