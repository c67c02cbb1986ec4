# iCub visual servoing (thesis ch. 9) with Pinocchio's Jacobian: the control split and the
# asterisk test without learning. Drake physics (PD actuators), ideal stereo perception
# (true ball centre projected, quantized to 0.1 px, the precision of the rendered sub-pixel
# centroids); `--set task_space.perception=stereo` renders both cameras every step.
experiment: icub-visual-servoing
description: iCub left arm + neck, ball seen by two head cameras, analytic Jacobian split into arm (reach) and neck (track) columns; asterisk test (thesis 9.3)
# robot and task_space.kind are fixed by the experiment: catalog icub-left-arm-neck's arm
# and neck, the perceived ball centre in the head frame.
robot: {name: icub-left-arm-neck}
task_space: {kind: cartesian, perception: ideal, quantum: 0.1, target_quantum: 0.1}
learner: {name: analytic, params: {}}
controller: {kind: svd, damping: 0.005, secondary: center, secondary_gain: 0.5, v_max: 0.30, accel: 0.60, head_gain: 3.0, head_speed: 0.30, dq_max: 2.0}
plant: {kind: physics, dt: 0.05, time_step: 0.005, kp: 100.0, kd: 4.0, effort_limit: 40.0, gravity_feedforward: true}
protocol: {train_steps: 2000, test_every: 1000, task_distance: 0.05, goal_threshold: 0.01, step_limit: 100, walk_box: 0.25, explore: 0.0}
asterisk: {center: [-0.31, -0.16, 0.19], radius: 0.10, rays: 8}
runs: 1
seed: 0
