name: delta
description: Clavel's Delta, 3 DOF, three arms with real parallelograms (loops through the platform)
urdf: delta.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, -0.5109740970346667]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [x, y, z]
workspace:
  x: [-0.03, 0.03]
  y: [-0.03, 0.03]
  z: [-0.540974097035, -0.480974097035]
chains:
- name: leg1
  joints: [leg1_r, leg1_a_u1, leg1_a_u2, leg1_b_u1, leg1_b_u2]
  actuated: [leg1_r]
  closures:
  - {type: point, chain_frame: leg1_a_s, platform_frame: platform_leg1_a}
  - {type: point, chain_frame: leg1_b_s, platform_frame: platform_leg1_b}
- name: leg2
  joints: [leg2_r, leg2_a_u1, leg2_a_u2, leg2_b_u1, leg2_b_u2]
  actuated: [leg2_r]
  closures:
  - {type: point, chain_frame: leg2_a_s, platform_frame: platform_leg2_a}
  - {type: point, chain_frame: leg2_b_s, platform_frame: platform_leg2_b}
- name: leg3
  joints: [leg3_r, leg3_a_u1, leg3_a_u2, leg3_b_u1, leg3_b_u2]
  actuated: [leg3_r]
  closures:
  - {type: point, chain_frame: leg3_a_s, platform_frame: platform_leg3_a}
  - {type: point, chain_frame: leg3_b_s, platform_frame: platform_leg3_b}
wrenches:
- {name: leg1_motor, chain: leg1, kind: actuation, type: joint, joint: leg1_r, stiffness: 40000.0, damping: 5.0,
  clearance: 0.0}
- name: leg1_couple_b
  chain: leg1
  kind: constraint
  type: torque
  direction: {along_joint: leg1_a_u2}
  point: leg1_elbow
  link: leg1_arm
  stiffness: 6000.0
  damping: 5.0
  clearance: 0.0
- {name: leg2_motor, chain: leg2, kind: actuation, type: joint, joint: leg2_r, stiffness: 40000.0, damping: 5.0,
  clearance: 0.0}
- name: leg2_couple_b
  chain: leg2
  kind: constraint
  type: torque
  direction: {along_joint: leg2_a_u2}
  point: leg2_elbow
  link: leg2_arm
  stiffness: 6000.0
  damping: 5.0
  clearance: 0.0
- {name: leg3_motor, chain: leg3, kind: actuation, type: joint, joint: leg3_r, stiffness: 40000.0, damping: 5.0,
  clearance: 0.0}
- name: leg3_couple_b
  chain: leg3
  kind: constraint
  type: torque
  direction: {along_joint: leg3_a_u2}
  point: leg3_elbow
  link: leg3_arm
  stiffness: 6000.0
  damping: 5.0
  clearance: 0.0
