# The robot catalog: `kinlearn robots` lists it, kinlearn.robots.load_robot(name) loads an entry.
# urdf: a path relative to this folder, or erd:<path> inside example-robot-data's robots folder.
# root: the link welded to the world (Drake) / the fixed base (Pinocchio).
# joints: the learned chain, in order. ee_frame: the end-effector frame (a link or fixed frame).
# ref_frame: positions and Jacobians are expressed in this frame (default: world).
# default: default posture of the chain [rad]. locked: posture of the other joints [rad] (default 0).
arm7:
  summary: thesis 7-DoF anthropomorphic arm (Stalph 2014, Fig. 8.3)
  urdf: arm7/arm7.urdf
  root: shoulder
  joints: [shoulder_flexion, shoulder_abduction, shoulder_rotation, elbow_flexion,
           forearm_pronation, wrist_abduction, wrist_flexion]
  ee_frame: hand_tip
  default: [0.95, 0.0, 0.0, 1.4, 0.15, 0.0, 0.1]
planar2:
  summary: two-link planar arm (Stalph 2014, Fig. 1.1)
  urdf: planar2/planar2.urdf
  root: base
  joints: [joint1, joint2]
  ee_frame: tip
  default: [0.3, 1.0]
icub-left-arm:
  summary: iCub left arm, 7 joints, hand in the root frame (example-robot-data)
  urdf: erd:icub_description/robots/icub.urdf
  root: root_link
  joints: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow,
           l_wrist_prosup, l_wrist_pitch, l_wrist_yaw]
  ee_frame: l_hand_dh_frame
  default: [-0.6, 0.5, 0.3, 1.2, 0.0, 0.0, 0.0]
icub-left-arm-neck:
  summary: iCub left shoulder pitch/roll/yaw, elbow, neck pitch/yaw; hand in the head frame (thesis ch. 9)
  urdf: erd:icub_description/robots/icub.urdf
  root: root_link
  joints: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, neck_pitch, neck_yaw]
  ee_frame: l_hand_dh_frame
  ref_frame: head
  default: [-0.6, 0.5, 0.3, 1.2, -0.3, 0.0]
panda:
  summary: Franka Emika Panda, 7 joints, hand TCP (example-robot-data)
  urdf: erd:panda_description/urdf/panda.urdf
  root: panda_link0
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  ee_frame: panda_hand_tcp
  default: [0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]
ur5:
  summary: Universal Robots UR5, 6 joints, tool0 (example-robot-data)
  urdf: erd:ur_description/urdf/ur5_robot.urdf
  root: world
  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
  ee_frame: tool0
  default: [0.0, -1.2, 1.4, -1.8, -1.57, 0.0]
