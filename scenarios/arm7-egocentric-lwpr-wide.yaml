description: arm7, egocentric task space, LWPR zeroth order on joint angles in radians with wider and more overlapping RFs, init_D 12 and w_gen 0.3, and the library's full derivative (session 21's setting, measured against arm7-egocentric-lwpr as it then was, init_D 20 with the full derivative) (thesis 8.5.4 has init_D 27, w_gen 0.1; measured better in PE and AE on every test set Cartesian, in PE on every one and AE on two of four egocentric, with fewer RFs; docs/results/lwpr.md, section Wider RFs), relative prediction cutoff
robot: {name: arm7}
task_space: {kind: egocentric, viewpoint: [-0.15, 0.10, 0.0]}
learner: {name: lwpr, params: {init_D: 12.0, w_gen: 0.3, joint_units: rad, cutoff_mode: relative, zeroth_jacobian: full}}
controller: {kind: svd, damping: 0.005, secondary: center}
plant: {kind: kinematic, dt: 0.05}
protocol: {train_steps: 200000, test_every: 1000, test_tasks: 100, task_distance: 0.10, goal_threshold: 0.03, step_limit: 100, test_secondary_gain: 0.1}
runs: 20
seed: 0
