# iCub visual servoing (thesis ch. 9) learned by XCSF from perceived ball positions: 50 k steps
# of goal babbling (with 0.1 rad/s exploration noise: the neck has no secondary constraint and
# would never move under J = 0), asterisk test every 1000 steps, condensation from 35 k steps on and
# greedy compaction (thesis 4.5.2) at 49.5 k learned samples (thesis Fig. 9.6d: ~30 RFs left).
# Ideal perception quantized to 0.1 px: the precision of the rendered sub-pixel centroids
# (docs/icub.md). Any learner: `--set learner.name=rbfn --set learner.params={}`.
experiment: icub-visual-servoing
description: iCub left arm + neck, XCSF learns the 3 x 6 Jacobian of the perceived ball from goal babbling, split into arm and neck columns; asterisk tests (thesis 9.3, Fig. 9.5-9.6)
# robot and task_space.kind are fixed by the experiment: catalog icub-left-arm-neck's arm
# and neck, the perceived ball centre in the head frame.
robot: {name: icub-left-arm-neck}
task_space: {kind: cartesian, perception: ideal, quantum: 0.1, target_quantum: 0.1}
learner: {name: xcsf, params: {n_max: 2000, eps0: 0.005, theta_ga: 200, cover_radius_min: 0.3, cover_radius_max: 0.3, condense_after: 35000, compact_at: 49500}}
controller: {kind: svd, damping: 0.005, secondary: center, secondary_gain: 0.5, v_max: 0.30, accel: 0.60, head_gain: 3.0, head_speed: 0.30, dq_max: 2.0}
plant: {kind: physics, dt: 0.05, time_step: 0.005, kp: 100.0, kd: 4.0, effort_limit: 40.0, gravity_feedforward: true}
protocol: {train_steps: 50000, test_every: 1000, task_distance: 0.05, goal_threshold: 0.01, step_limit: 100, walk_box: 0.25, explore: 0.1}
asterisk: {center: [-0.31, -0.16, 0.19], radius: 0.10, rays: 8}
runs: 1
seed: 0
