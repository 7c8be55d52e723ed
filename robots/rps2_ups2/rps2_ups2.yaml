name: rps2_ups2
description: 2RPS+2UPS parallel mechanism, 4 DOF (paper application II)
urdf: rps2_ups2.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.7]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [x, z, roll, pitch]
workspace:
  x: [-0.03, 0.03]
  z: [0.65, 0.75]
  roll: [-0.1, 0.1]
  pitch: [-0.1, 0.1]
chains:
- name: leg1
  joints: [leg1_r, leg1_p]
  actuated: [leg1_p]
  closure: {type: point, chain_frame: leg1_upper, platform_frame: platform_s1}
- name: leg2
  joints: [leg2_u1, leg2_u2, leg2_p]
  actuated: [leg2_p]
  closure: {type: point, chain_frame: leg2_upper, platform_frame: platform_s2}
- name: leg3
  joints: [leg3_r, leg3_p]
  actuated: [leg3_p]
  closure: {type: point, chain_frame: leg3_upper, platform_frame: platform_s3}
- name: leg4
  joints: [leg4_u1, leg4_u2, leg4_p]
  actuated: [leg4_p]
  closure: {type: point, chain_frame: leg4_upper, platform_frame: platform_s4}
wrenches:
- name: leg1_actuation
  chain: leg1
  kind: actuation
  type: force
  joint: leg1_p
  direction: {from: leg1_r, to: leg1_upper}
  point: leg1_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg1_constraint
  chain: leg1
  kind: constraint
  type: force
  direction: {along_joint: leg1_r}
  point: leg1_upper
  link: leg1_upper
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
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg3_actuation
  chain: leg3
  kind: actuation
  type: force
  joint: leg3_p
  direction: {from: leg3_r, to: leg3_upper}
  point: leg3_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg3_constraint
  chain: leg3
  kind: constraint
  type: force
  direction: {along_joint: leg3_r}
  point: leg3_upper
  link: leg3_upper
  stiffness: 50000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg4_actuation
  chain: leg4
  kind: actuation
  type: force
  joint: leg4_p
  direction: {from: leg4_u1, to: leg4_upper}
  point: leg4_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
