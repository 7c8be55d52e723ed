name: a3_head
description: A3-type head, 3RPS, 3 DOF (paper application III)
urdf: a3_head.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.7]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: [z, roll, pitch]
workspace:
  z: [0.65, 0.75]
  roll: [-0.1, 0.1]
  pitch: [-0.1, 0.1]
chains:
- name: leg1
  joints: [leg1_r, leg1_p]
  actuated: [leg1_p]
  closure: {type: point, chain_frame: leg1_upper, platform_frame: platform_s1}
- name: leg2
  joints: [leg2_r, leg2_p]
  actuated: [leg2_p]
  closure: {type: point, chain_frame: leg2_upper, platform_frame: platform_s2}
- name: leg3
  joints: [leg3_r, leg3_p]
  actuated: [leg3_p]
  closure: {type: point, chain_frame: leg3_upper, platform_frame: platform_s3}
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
  direction: {from: leg2_r, to: leg2_upper}
  point: leg2_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg2_constraint
  chain: leg2
  kind: constraint
  type: force
  direction: {along_joint: leg2_r}
  point: leg2_upper
  link: leg2_upper
  stiffness: 50000000.0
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
