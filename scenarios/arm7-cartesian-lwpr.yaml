description: arm7, cartesian task space, LWPR zeroth order, joint angles in radians (the LWPR library's default input scaling), J as the activation-weighted mean of the local slopes (zeroth_jacobian slopes, beyond the library, whose derivative also differentiates the weights; better on every test set), the slopes weighted by kernels sqrt(2) wider than the RFs' own (slopes_D_scale 0.5, beyond the library; chosen on a fifth test set), init_D 30 (thesis 8.5.4 says 27; 30 gives the thesis' population size on this protocol with these rules), prediction cutoff relative to the query's best trustworthy RF (beyond the library, so that no Jacobian row is zero off the trained region); all in docs/results/lwpr.md
robot: {name: arm7}
task_space: {kind: cartesian}
learner: {name: lwpr, params: {init_D: 30.0, joint_units: rad, cutoff_mode: relative, zeroth_jacobian: slopes, slopes_D_scale: 0.5}}
controller: {kind: svd, damping: 0.005, secondary: center}
plant: {kind: kinematic, dt: 0.05}
protocol: {train_steps: 200000, test_every: 1000, test_tasks: 100, task_distance: 0.10, goal_threshold: 0.03, step_limit: 100, test_secondary_gain: 0.1}
runs: 20
seed: 0
