name: ups8
description: redundantly actuated hexapod, 8UPS, 6 DOF, 8 actuation wrenches
urdf: ups8.urdf
platform: platform
home_pose:
  position: [0.0, 0.0, 0.8]
  rpy: [0.0, 0.0, 0.0]
independent_coordinates: null
workspace:
  x: [-0.05, 0.05]
  y: [-0.05, 0.05]
  z: [0.75, 0.85]
  roll: [-0.1, 0.1]
  pitch: [-0.1, 0.1]
  yaw: [-0.1, 0.1]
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
  joints: [leg4_u1, leg4_u2, leg4_p]
  actuated: [leg4_p]
  closure: {type: point, chain_frame: leg4_upper, platform_frame: platform_s4}
- name: leg5
  joints: [leg5_u1, leg5_u2, leg5_p]
  actuated: [leg5_p]
  closure: {type: point, chain_frame: leg5_upper, platform_frame: platform_s5}
- name: leg6
  joints: [leg6_u1, leg6_u2, leg6_p]
  actuated: [leg6_p]
  closure: {type: point, chain_frame: leg6_upper, platform_frame: platform_s6}
- name: leg7
  joints: [leg7_u1, leg7_u2, leg7_p]
  actuated: [leg7_p]
  closure: {type: point, chain_frame: leg7_upper, platform_frame: platform_s7}
- name: leg8
  joints: [leg8_u1, leg8_u2, leg8_p]
  actuated: [leg8_p]
  closure: {type: point, chain_frame: leg8_upper, platform_frame: platform_s8}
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
  direction: {from: leg3_u1, to: leg3_upper}
  point: leg3_upper
  stiffness: 20000000.0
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
- name: leg5_actuation
  chain: leg5
  kind: actuation
  type: force
  joint: leg5_p
  direction: {from: leg5_u1, to: leg5_upper}
  point: leg5_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg6_actuation
  chain: leg6
  kind: actuation
  type: force
  joint: leg6_p
  direction: {from: leg6_u1, to: leg6_upper}
  point: leg6_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg7_actuation
  chain: leg7
  kind: actuation
  type: force
  joint: leg7_p
  direction: {from: leg7_u1, to: leg7_upper}
  point: leg7_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
- name: leg8_actuation
  chain: leg8
  kind: actuation
  type: force
  joint: leg8_p
  direction: {from: leg8_u1, to: leg8_upper}
  point: leg8_upper
  stiffness: 20000000.0
  damping: 2000.0
  clearance: 1.0e-05
