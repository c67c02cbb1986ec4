# Session 2's study protocol: the joint-centre constraint at gain 1 in the test phases too
# (no protocol.test_secondary_gain; docs/results.md, "The joint-centre constraint in the test
# phases"). The shipped scenarios test at 0.1: add --set protocol.test_secondary_gain=0.1.
description: arm7, cartesian task space, RBFN 3^7, sigma 0.3, trained on the network's error (gradient rule, beyond the thesis)
robot: {name: arm7}
task_space: {kind: cartesian}
learner: {name: rbfn, params: {grid: 3, sigma: 0.3, trainer: gradient, error: global, learning_rate: 0.5}}
controller: {kind: svd, damping: 0.005, secondary: center}
plant: {kind: kinematic, dt: 0.05}
protocol: {train_steps: 200000, test_every: 1000, test_tasks: 100, task_distance: 0.10, goal_threshold: 0.03, step_limit: 100}
runs: 20
seed: 0
