description: arm7, cartesian task space, RBFN 3^7 neurons, sigma 0.25 (thesis 8.5.2), trained with 0.4 rad/s Gaussian exploration noise on the joint command (beyond the thesis; every run reaches every test goal from 18 k steps on, at about 2 deg more AE than arm7-cartesian-rbfn; docs/results.md, "Exploration noise in training")
robot: {name: arm7}
task_space: {kind: cartesian}
learner: {name: rbfn, params: {grid: 3, sigma: 0.25}}
controller: {kind: svd, damping: 0.005, secondary: center}
plant: {kind: kinematic, dt: 0.05}
protocol: {train_steps: 200000, test_every: 1000, test_tasks: 100, task_distance: 0.10, goal_threshold: 0.03, step_limit: 100, test_secondary_gain: 0.1, explore: 0.4}
runs: 20
seed: 0
