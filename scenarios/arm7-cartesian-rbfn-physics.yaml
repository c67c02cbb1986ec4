description: arm7, cartesian task space, RBFN 3^7 = 2187 neurons, sigma 0.25, on the physics plant (a Drake MultibodyPlant with PD actuators and gravity feedforward; beyond the thesis, whose arm is kinematic)
robot: {name: arm7}
task_space: {kind: cartesian}
learner: {name: rbfn, params: {grid: 3, sigma: 0.25}}
controller: {kind: svd, damping: 0.005, secondary: center}
plant: {kind: physics, dt: 0.05, time_step: 0.005, kp: 400.0, kd: 40.0, gravity_feedforward: true}
protocol: {train_steps: 200000, test_every: 1000, test_tasks: 100, task_distance: 0.10, goal_threshold: 0.03, step_limit: 100, test_secondary_gain: 0.1}
runs: 20
seed: 0
