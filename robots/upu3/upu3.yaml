name: upu3
description: Tsai's translational 3-UPU, 3 DOF, one constraint couple per leg
urdf: upu3.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.55]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [x, y, z]
workspace:
  x: [-0.03, 0.03]
  y: [-0.03, 0.03]
  z: [0.5, 0.6]
chains:
- name: leg1
  joints: [leg1_u1, leg1_u2, leg1_p, leg1_u3, leg1_u4]
  actuated: [leg1_p]
  closure: {type: weld, chain_frame: leg1_tip, platform_frame: platform_u1}
- name: leg2
  joints: [leg2_u1, leg2_u2, leg2_p, leg2_u3, leg2_u4]
  actuated: [leg2_p]
  closure: {type: weld, chain_frame: leg2_tip, platform_frame: platform_u2}
- name: leg3
  joints: [leg3_u1, leg3_u2, leg3_p, leg3_u3, leg3_u4]
  actuated: [leg3_p]
  closure: {type: weld, chain_frame: leg3_tip, platform_frame: platform_u3}
wrenches:
- name: leg1_actuation
  chain: leg1
  kind: actuation
  type: force
  joint: leg1_p
  direction: {from: leg1_u1, to: leg1_upper}
  point: leg1_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg1_couple
  chain: leg1
  kind: constraint
  type: torque
  direction:
    normal_to: [leg1_u1, leg1_u2]
  link: leg1_tip
  stiffness: 40000.0
  damping: 500.0
  clearance: 0.0001
- name: leg2_actuation
  chain: leg2
  kind: actuation
  type: force
  joint: leg2_p
  direction: {from: leg2_u1, to: leg2_upper}
  point: leg2_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg2_couple
  chain: leg2
  kind: constraint
  type: torque
  direction:
    normal_to: [leg2_u1, leg2_u2]
  link: leg2_tip
  stiffness: 40000.0
  damping: 500.0
  clearance: 0.0001
- name: leg3_actuation
  chain: leg3
  kind: actuation
  type: force
  joint: leg3_p
  direction: {from: leg3_u1, to: leg3_upper}
  point: leg3_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg3_couple
  chain: leg3
  kind: constraint
  type: torque
  direction:
    normal_to: [leg3_u1, leg3_u2]
  link: leg3_tip
  stiffness: 40000.0
  damping: 500.0
  clearance: 0.0001
