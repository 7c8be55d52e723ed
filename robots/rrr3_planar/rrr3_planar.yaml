name: rrr3_planar
description: 'planar 3-RRR, 3 DOF, overconstrained: 3 actuation + 9 constraint wrenches'
urdf: rrr3_planar.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.05]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [x, y, yaw]
workspace:
  x: [-0.02, 0.02]
  y: [-0.02, 0.02]
  yaw: [-0.1, 0.1]
chains:
- name: leg1
  joints: [leg1_r1, leg1_r2, leg1_r3]
  actuated: [leg1_r1]
  closure: {type: weld, chain_frame: leg1_tip, platform_frame: platform_c1}
- name: leg2
  joints: [leg2_r1, leg2_r2, leg2_r3]
  actuated: [leg2_r1]
  closure: {type: weld, chain_frame: leg2_tip, platform_frame: platform_c2}
- name: leg3
  joints: [leg3_r1, leg3_r2, leg3_r3]
  actuated: [leg3_r1]
  closure: {type: weld, chain_frame: leg3_tip, platform_frame: platform_c3}
wrenches:
- {name: leg1_actuation, chain: leg1, kind: actuation, type: joint, joint: leg1_r1, stiffness: 20000.0,
  damping: 20.0, clearance: 0.0001}
- name: leg1_force_z
  chain: leg1
  kind: constraint
  type: force
  direction: {along_joint: leg1_r3}
  point: leg1_r3
  link: leg1_distal
  stiffness: 5000000.0
  damping: 500.0
  clearance: 1.0e-05
- name: leg1_couple_along
  chain: leg1
  kind: constraint
  type: torque
  direction:
    vector: [0.0, 0.0, 1.0]
    frame: leg1_distal
  link: leg1_distal
  stiffness: 30000.0
  damping: 10.0
  clearance: 0.0001
- name: leg1_couple_across
  chain: leg1
  kind: constraint
  type: torque
  direction:
    vector: [1.0, 0.0, 0.0]
    frame: leg1_distal
  link: leg1_distal
  stiffness: 50000.0
  damping: 10.0
  clearance: 0.0001
- {name: leg2_actuation, chain: leg2, kind: actuation, type: joint, joint: leg2_r1, stiffness: 20000.0,
  damping: 20.0, clearance: 0.0001}
- name: leg2_force_z
  chain: leg2
  kind: constraint
  type: force
  direction: {along_joint: leg2_r3}
  point: leg2_r3
  link: leg2_distal
  stiffness: 5000000.0
  damping: 500.0
  clearance: 1.0e-05
- name: leg2_couple_along
  chain: leg2
  kind: constraint
  type: torque
  direction:
    vector: [0.0, 0.0, 1.0]
    frame: leg2_distal
  link: leg2_distal
  stiffness: 30000.0
  damping: 10.0
  clearance: 0.0001
- name: leg2_couple_across
  chain: leg2
  kind: constraint
  type: torque
  direction:
    vector: [1.0, 0.0, 0.0]
    frame: leg2_distal
  link: leg2_distal
  stiffness: 50000.0
  damping: 10.0
  clearance: 0.0001
- {name: leg3_actuation, chain: leg3, kind: actuation, type: joint, joint: leg3_r1, stiffness: 20000.0,
  damping: 20.0, clearance: 0.0001}
- name: leg3_force_z
  chain: leg3
  kind: constraint
  type: force
  direction: {along_joint: leg3_r3}
  point: leg3_r3
  link: leg3_distal
  stiffness: 5000000.0
  damping: 500.0
  clearance: 1.0e-05
- name: leg3_couple_along
  chain: leg3
  kind: constraint
  type: torque
  direction:
    vector: [0.0, 0.0, 1.0]
    frame: leg3_distal
  link: leg3_distal
  stiffness: 30000.0
  damping: 10.0
  clearance: 0.0001
- name: leg3_couple_across
  chain: leg3
  kind: constraint
  type: torque
  direction:
    vector: [1.0, 0.0, 0.0]
    frame: leg3_distal
  link: leg3_distal
  stiffness: 50000.0
  damping: 10.0
  clearance: 0.0001
