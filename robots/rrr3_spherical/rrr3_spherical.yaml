name: rrr3_spherical
description: spherical 3-RRR of the Agile-Eye kind, 3 DOF, 3 actuation + 9 constraint wrenches
urdf: rrr3_spherical.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.3]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [roll, pitch, yaw]
workspace:
  roll: [-0.1, 0.1]
  pitch: [-0.1, 0.1]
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
- {name: leg1_actuation, chain: leg1, kind: actuation, type: joint, joint: leg1_r1, stiffness: 3000.0,
  damping: 2.0, clearance: 0.0001}
- name: leg1_force_x
  chain: leg1
  kind: constraint
  type: force
  direction:
    vector: [1.0, 0.0, 0.0]
    frame: leg1_distal
  point: platform
  link: leg1_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- name: leg1_force_y
  chain: leg1
  kind: constraint
  type: force
  direction:
    vector: [0.0, 1.0, 0.0]
    frame: leg1_distal
  point: platform
  link: leg1_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- name: leg1_force_z
  chain: leg1
  kind: constraint
  type: force
  direction:
    vector: [0.0, 0.0, 1.0]
    frame: leg1_distal
  point: platform
  link: leg1_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- {name: leg2_actuation, chain: leg2, kind: actuation, type: joint, joint: leg2_r1, stiffness: 3000.0,
  damping: 2.0, clearance: 0.0001}
- name: leg2_force_x
  chain: leg2
  kind: constraint
  type: force
  direction:
    vector: [1.0, 0.0, 0.0]
    frame: leg2_distal
  point: platform
  link: leg2_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- name: leg2_force_y
  chain: leg2
  kind: constraint
  type: force
  direction:
    vector: [0.0, 1.0, 0.0]
    frame: leg2_distal
  point: platform
  link: leg2_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- name: leg2_force_z
  chain: leg2
  kind: constraint
  type: force
  direction:
    vector: [0.0, 0.0, 1.0]
    frame: leg2_distal
  point: platform
  link: leg2_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- {name: leg3_actuation, chain: leg3, kind: actuation, type: joint, joint: leg3_r1, stiffness: 3000.0,
  damping: 2.0, clearance: 0.0001}
- name: leg3_force_x
  chain: leg3
  kind: constraint
  type: force
  direction:
    vector: [1.0, 0.0, 0.0]
    frame: leg3_distal
  point: platform
  link: leg3_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- name: leg3_force_y
  chain: leg3
  kind: constraint
  type: force
  direction:
    vector: [0.0, 1.0, 0.0]
    frame: leg3_distal
  point: platform
  link: leg3_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
- name: leg3_force_z
  chain: leg3
  kind: constraint
  type: force
  direction:
    vector: [0.0, 0.0, 1.0]
    frame: leg3_distal
  point: platform
  link: leg3_distal
  stiffness: 2000000.0
  damping: 200.0
  clearance: 1.0e-05
