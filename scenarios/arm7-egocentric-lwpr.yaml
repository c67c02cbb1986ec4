description: arm7, egocentric task space, LWPR zeroth order, joint angles in radians (the LWPR library's default input scaling), init_D 20 (thesis 8.5.4 says 27; 20 gives the thesis' ~2,000 RFs on this protocol), prediction cutoff relative to the query's best trustworthy RF (beyond the library, so that no Jacobian row is zero off the trained region); both in docs/results/lwpr.md
robot: {name: arm7}
task_space: {kind: egocentric, viewpoint: [-0.15, 0.10, 0.0]}
learner: {name: lwpr, params: {init_D: 20.0, joint_units: rad, cutoff_mode: relative}}
controller: {kind: svd, damping: 0.005, secondary: center}
plant: {kind: kinematic, dt: 0.05}
protocol: {train_steps: 200000, test_every: 1000, test_tasks: 100, task_distance: 0.10, goal_threshold: 0.03, step_limit: 100, test_secondary_gain: 0.1}
runs: 20
seed: 0
