name: tricept
description: Tricept-based prototype, 3UPS+1PU, 3 DOF (paper application IV, Table 1)
urdf: tricept.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.888]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [tool_x, tool_y, tool_z]
tool_point: [0.0, 0.0, 0.312]
workspace:
  tool_x: [-0.025, 0.025]
  tool_y: [-0.025, 0.025]
  tool_z: [1.15, 1.25]
chains:
- name: leg1
  joints: [leg1_u1, leg1_u2, leg1_p]
  actuated: [leg1_p]
  closure: {type: point, chain_frame: leg1_upper, platform_frame: platform_s1}
- name: leg2
  joints: [leg2_u1, leg2_u2, leg2_p]
  actuated: [leg2_p]
  closure: {type: point, chain_frame: leg2_upper, platform_frame: platform_s2}
- name: leg3
  joints: [leg3_u1, leg3_u2, leg3_p]
  actuated: [leg3_p]
  closure: {type: point, chain_frame: leg3_upper, platform_frame: platform_s3}
- name: leg4
  joints: [leg4_p, leg4_u1, leg4_u2]
  actuated: []
  closure: {type: weld, chain_frame: leg4_tip, platform_frame: platform}
wrenches:
- name: leg1_actuation
  chain: leg1
  kind: actuation
  type: force
  joint: leg1_p
  direction: {from: leg1_u1, to: leg1_upper}
  point: leg1_upper
  stiffness: 50000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg2_actuation
  chain: leg2
  kind: actuation
  type: force
  joint: leg2_p
  direction: {from: leg2_u1, to: leg2_upper}
  point: leg2_upper
  stiffness: 50000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg3_actuation
  chain: leg3
  kind: actuation
  type: force
  joint: leg3_p
  direction: {from: leg3_u1, to: leg3_upper}
  point: leg3_upper
  stiffness: 50000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg4_force_u1
  chain: leg4
  kind: constraint
  type: force
  direction: {along_joint: leg4_u1}
  point: leg4_u1
  link: leg4_slider
  stiffness: 83100000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg4_force_u2
  chain: leg4
  kind: constraint
  type: force
  direction:
    normal_to: [leg4_p, leg4_u1]
  point: leg4_u1
  link: leg4_slider
  stiffness: 83100000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg4_torque_p
  chain: leg4
  kind: constraint
  type: torque
  direction:
    normal_to: [leg4_u1, leg4_u2]
  link: leg4_slider
  stiffness: 2540000.0
  damping: 2000.0
  clearance: 1.0e-05
