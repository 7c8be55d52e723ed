# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 4. Your own robot
#
# **Question.** How do I describe a parallel robot of my own, written by hand as a URDF of its
# open tree plus a loop-closure spec (`docs/robot_format.md`), get its constraint wrenches
# without deriving reciprocal screws on paper, check the description, and get its vibration
# modes?
#
# The robot here is a small **translational 3-UPU** (Tsai's): three legs, each a universal
# joint at the base, an actuated prismatic joint along the leg and a universal joint at the
# platform, with the two middle revolute axes parallel and the outer two parallel. Each leg is
# *welded* to the platform at its last link (`closure: {type: weld}`: the platform universal
# joint is written as two revolute joints of the chain), and each actuator is locked by a
# `type: joint` wrench (the wrench dual to the locked joint; stiffness in the joint's units,
# N/m for this prismatic joint). Every number is written below; nothing comes from the
# parametric builder.
#
# | | |
# | --- | --- |
# | base / platform joint circle radius | 0.45 m / 0.15 m, legs at azimuth 90, 210, 330 deg |
# | home | platform 0.40 m above the base, level; legs 0.50 m long, tilted inwards |
# | lower leg link | 2.0 kg, mass centre 0.15 m from the base joint |
# | upper leg link | 1.2 kg, mass centre 0.14 m below the platform joint |
# | platform | 6.0 kg, mass centre 0.02 m above its joint plane, inertia diag(0.06, 0.06, 0.11) kg m^2 |
# | actuator stiffness, damping | 2.0e7 N/m, 1500 N s/m per leg |
# | constraint couple stiffness, damping | 1.0e5 N m/rad, 800 N m s/rad per leg |

# %%
import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import yaml

import spm_vib
from spm_vib import DIRECTION_NAMES
from spm_vib.sweeps.sweep import sweep_poses, workspace_grid

np.set_printoptions(precision=4, linewidth=110)
folder = Path(tempfile.mkdtemp(prefix="spm_vib_my_upu_"))   # the robot's two files go here

# %% [markdown]
# ## The URDF, by hand
#
# Each leg is written in its own frame: the base universal joint's origin carries the leg's
# azimuth (yaw) and its inward tilt (pitch), so that in that frame the first revolute axis is
# `y` (tangent to the base circle), the second `x`, the prismatic joint `z` (along the leg).
# The platform universal joint repeats the axes in reverse order, 0.5 m up the leg. The
# platform frame `platform_legN` is given the leg frame's orientation, so that at home the weld
# closes with the leg's last link `legN_tip` exactly. Cross links and the tip are massless.
# One leg is written once and filled in for the three azimuths.

# %%
BASE_RADIUS, PLATFORM_RADIUS, HEIGHT = 0.45, 0.15, 0.40    # m
AZIMUTHS_DEG = (90.0, 210.0, 330.0)
LEG_LENGTH = math.hypot(BASE_RADIUS - PLATFORM_RADIUS, HEIGHT)   # 0.5 m
TILT = math.atan2(PLATFORM_RADIUS - BASE_RADIUS, HEIGHT)         # pitch of the leg frame, rad

LEG = """
  <!-- leg {n}: U (u1, u2) at the base, P along the leg, U (u3, u4) at the platform -->
  <link name="leg{n}_cross1"/>
  <joint name="leg{n}_u1" type="revolute">
    <parent link="base"/><child link="leg{n}_cross1"/>
    <origin xyz="{bx!r} {by!r} 0" rpy="0 {tilt!r} {yaw!r}"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="leg{n}_lower">
    <inertial><origin xyz="0 0 0.15"/><mass value="2.0"/>
      <inertia ixx="0.0153" ixy="0" ixz="0" iyy="0.0153" iyz="0" izz="0.000625"/></inertial>
  </link>
  <joint name="leg{n}_u2" type="revolute">
    <parent link="leg{n}_cross1"/><child link="leg{n}_lower"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="leg{n}_upper">
    <inertial><origin xyz="0 0 0.36"/><mass value="1.2"/>
      <inertia ixx="0.0079" ixy="0" ixz="0" iyy="0.0079" iyz="0" izz="0.00024"/></inertial>
  </link>
  <joint name="leg{n}_p" type="prismatic">
    <parent link="leg{n}_lower"/><child link="leg{n}_upper"/>
    <axis xyz="0 0 1"/><limit lower="-0.15" upper="0.15" effort="1" velocity="1"/>
  </joint>
  <link name="leg{n}_cross2"/>
  <joint name="leg{n}_u3" type="revolute">
    <parent link="leg{n}_upper"/><child link="leg{n}_cross2"/>
    <origin xyz="0 0 {length!r}"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="leg{n}_tip"/>
  <joint name="leg{n}_u4" type="revolute">
    <parent link="leg{n}_cross2"/><child link="leg{n}_tip"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="platform_leg{n}"/>
  <joint name="platform_leg{n}_fixed" type="fixed">
    <parent link="platform"/><child link="platform_leg{n}"/>
    <origin xyz="{px!r} {py!r} 0" rpy="0 {tilt!r} {yaw!r}"/>
  </joint>
"""

legs = []
for n, degrees in enumerate(AZIMUTHS_DEG, start=1):
    yaw = math.radians(degrees)
    c, s = math.cos(yaw), math.sin(yaw)
    legs.append(LEG.format(n=n, yaw=yaw, tilt=TILT, length=LEG_LENGTH,
                           bx=BASE_RADIUS * c, by=BASE_RADIUS * s, px=PLATFORM_RADIUS * c, py=PLATFORM_RADIUS * s))

URDF = f"""<?xml version="1.0"?>
<robot name="my_upu">
  <link name="base"/>
  <link name="platform">
    <inertial><origin xyz="0 0 0.02"/><mass value="6.0"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/><child link="platform"/>
  </joint>
{"".join(legs)}</robot>
"""
(folder / "my_upu.urdf").write_text(URDF)
print(legs[0])

# %% [markdown]
# ## The spec, first draft: chains, welds, actuators
#
# The chains list their joints from the base, the actuated joint, and the weld. The wrenches
# so far are the three locked actuators, `type: joint`. That is not yet a vibration model: the
# constraint wrenches are missing, and `spm_vib` says which platform motion is left without
# stiffness.

# %%
CHAINS = """\
name: my_upu
urdf: my_upu.urdf
description: translational 3-UPU written by hand (notebook 04)
platform: platform
home_pose: {position: [0.0, 0.0, 0.40], rpy: [0.0, 0.0, 0.0]}
independent_coordinates: [x, y, z]
workspace: {x: [-0.03, 0.03], y: [-0.03, 0.03], z: [0.37, 0.43]}
chains:
  - name: leg1
    joints: [leg1_u1, leg1_u2, leg1_p, leg1_u3, leg1_u4]
    actuated: [leg1_p]
    closure: {type: weld, chain_frame: leg1_tip, platform_frame: platform_leg1}
  - name: leg2
    joints: [leg2_u1, leg2_u2, leg2_p, leg2_u3, leg2_u4]
    actuated: [leg2_p]
    closure: {type: weld, chain_frame: leg2_tip, platform_frame: platform_leg2}
  - name: leg3
    joints: [leg3_u1, leg3_u2, leg3_p, leg3_u3, leg3_u4]
    actuated: [leg3_p]
    closure: {type: weld, chain_frame: leg3_tip, platform_frame: platform_leg3}
wrenches:
  - {name: leg1_actuation, chain: leg1, kind: actuation, type: joint, joint: leg1_p, stiffness: 2.0e+7, damping: 1500.0}
  - {name: leg2_actuation, chain: leg2, kind: actuation, type: joint, joint: leg2_p, stiffness: 2.0e+7, damping: 1500.0}
  - {name: leg3_actuation, chain: leg3, kind: actuation, type: joint, joint: leg3_p, stiffness: 2.0e+7, damping: 1500.0}
"""
spec_path = folder / "my_upu.yaml"
spec_path.write_text(CHAINS)
draft = spm_vib.load_robot(spec_path)   # names resolved, home assembled, wrenches checked
print("home closure residual:", draft.home.residual)
try:
    spm_vib.vibration_model(draft)
except spm_vib.SpmVibError as error:
    print(f"{type(error).__name__}: {error}")

# %% [markdown]
# ## The constraint wrenches, derived: `spm-vib wrenches`
#
# `spm-vib wrenches my_upu.yaml` (or `spm_vib.derived_wrench_system(robot)` and
# `spm_vib.wrenches_yaml(...)`) gives, per chain, the rank of its twist system, a basis of its
# constraint wrenches named in the robot's own frames where a direction form fits (checked at
# a pose near home too), its actuation wrenches, and a `wrenches:` block with placeholder
# stiffness and damping.

# %%
command = [sys.executable, "-m", "spm_vib.cli", "wrenches", str(spec_path)]
printed = subprocess.run(command, capture_output=True, text=True, check=True).stdout
print("$ spm-vib wrenches my_upu.yaml")
print(printed.replace(str(folder) + "/", ""))

# %% [markdown]
# Each leg has five joints and a weld: its twist system has rank 5 and one constraint wrench,
# a couple normal to the two universal-joint axes (`normal_to: [legN_u1, legN_u2]`), which is
# what stops the platform from turning. The derivation offers the actuation as a force along
# the leg; we keep our `type: joint` actuators and paste the three constraint couples below,
# stiffness and damping filled in. Their `link` (where the compliance sits: here the leg's last
# link, between it and the weld) is the derivation's default, which we keep.

# %%
PASTED = """\
  - {name: leg1_constraint_1, chain: leg1, kind: constraint, type: torque, direction: {normal_to: [leg1_u1, leg1_u2]}, link: leg1_tip, stiffness: 1.0e+5, damping: 800.0}
  - {name: leg2_constraint_1, chain: leg2, kind: constraint, type: torque, direction: {normal_to: [leg2_u1, leg2_u2]}, link: leg2_tip, stiffness: 1.0e+5, damping: 800.0}
  - {name: leg3_constraint_1, chain: leg3, kind: constraint, type: torque, direction: {normal_to: [leg3_u1, leg3_u2]}, link: leg3_tip, stiffness: 1.0e+5, damping: 800.0}
"""
spec_path.write_text(CHAINS + PASTED)

# the pasted entries are the derived ones (apart from the filled-in stiffness and damping)
derived = spm_vib.derived_wrench_system(draft)
derived_entries = [w.entry for chain in derived for w in chain.constraint]
pasted_entries = [{k: v for k, v in entry.items() if k not in ("stiffness", "damping")} for entry in yaml.safe_load(PASTED)]
assert pasted_entries == derived_entries, (pasted_entries, derived_entries)
print("twist-system ranks:", [chain.twist_rank for chain in derived])
couples = {w.entry["name"]: w.wrench[3:6] for chain in derived for w in chain.constraint}
for name, axis in couples.items():
    print(f"{name}: couple about {np.round(axis, 4)} (world, at home)")

# %% [markdown]
# ## Check it
#
# `spm-vib check` runs the cross-checks on any robot: chain Jacobians, symmetry and rank of `M`
# and `K`, mode orthogonality, Pinocchio's closed-loop references (closure, mass matrix,
# constrained accelerations), frame invariance of the three models with the robot moved and
# turned, and the overall model against the compliant one mode by mode.

# %%
printed = subprocess.run([sys.executable, "-m", "spm_vib.cli", "check", str(spec_path)], capture_output=True, text=True, check=True).stdout
print("$ spm-vib check my_upu.yaml")
print(printed)
robot = spm_vib.load_robot(spec_path)

# %% [markdown]
# ## Its modes, in the three models
#
# - *overall*: the paper's six-coordinate model, chains projected onto the platform with the
#   chain pseudo-inverse (a leg has only five screws here);
# - *compliant*: each constraint couple a virtual revolute joint between the leg's tip and the
#   weld, each locked actuator a spring joint, linearised by Pinocchio, no pseudo-inverse;
# - *ideal*: rigid constraints, actuators only: one mode per degree of freedom.

# %%
model = spm_vib.vibration_model(robot)
frequencies = {kind: model.structural(kind).modes().frequencies_hz for kind in ("overall", "compliant", "ideal")}
for kind, values in frequencies.items():
    print(f"{kind:10s} (Hz):", values)
compliant_modes = model.structural("compliant").modes()
print("compliant mode shapes (platform [rotation; translation] in the robot axes, columns = modes):")
print(np.where(np.abs(compliant_modes.shapes) < 1e-9, 0.0, compliant_modes.shapes))

N = 7
targets, axes = workspace_grid(robot, N)
result = sweep_poses(robot, targets, model="compliant")
print(f"{result.n_ok} of {result.n_poses} workspace poses evaluated (compliant model)")

fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4))
width = 0.27
for k, (kind, values) in enumerate(frequencies.items()):
    ax1.bar(np.arange(values.size) + (k - 1) * width, values, width, label=kind)
ax1.set_xticks(range(6), [f"mode {i + 1}" for i in range(6)])
ax1.set_ylabel("natural frequency (Hz)")
ax1.set_title("my_upu at home")
ax1.legend()
ax2.bar(range(6), compliant_modes.shapes[:, 0], color=["tab:blue"] * 3 + ["tab:orange"] * 3)
ax2.set_xticks(range(6), DIRECTION_NAMES, rotation=30)
ax2.axhline(0.0, color="k", lw=0.5)
ax2.set_title(f"compliant mode 1, {compliant_modes.frequencies_hz[0]:.1f} Hz: the platform turns")
image = ax3.pcolormesh(axes["x"] * 1e3, axes["y"] * 1e3, result.first_frequency_hz.reshape(N, N).T, shading="auto")
fig.colorbar(image, ax=ax3, label="first natural frequency (Hz), compliant")
ax3.set_xlabel("x (mm)")
ax3.set_ylabel("y (mm)")
ax3.set_aspect("equal")
ax3.set_title("over the x-y workspace at z = 0.40 m")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Answer
#
# Write the open tree as a URDF (platform on a floating joint, one branch per chain; a joint at
# the platform is written as joints of the chain ending in a `weld`, a spherical joint is left
# out as a `point` closure), and a spec with the chains, their closures and one actuation wrench
# per actuated joint. `spm-vib wrenches` then derives each chain's constraint wrenches and writes
# them as a block to paste, stiffness and damping to fill in; `spm-vib check` cross-checks the
# result. For this 3-UPU the actuators alone set only the ideal model's three translational
# modes; the first modes of the real (compliant) robot are platform rotations held by the
# constraint couples, far below them (printed above). The overall model agrees with the
# compliant one on the first pair to 5 % but not on the third mode: a chain with fewer than six
# screws goes through the pseudo-inverse there, and `spm-vib check` warns. For such robots use
# `--model compliant`.

# %%
shutil.rmtree(folder)   # the robot's files were in a temporary folder; keep yours somewhere safe

RESULTS = {
    "frequencies_hz": {kind: values.tolist() for kind, values in frequencies.items()},
    "home_closure_residual": robot.home.residual,
    "twist_ranks": [chain.twist_rank for chain in derived],
    "derived_constraint_entries": derived_entries,
    "derived_couple_axes": {name: axis.tolist() for name, axis in couples.items()},
    "sweep_ok": [result.n_ok, result.n_poses],
    "first_frequency_range_hz": [float(np.min(result.first_frequency_hz)), float(np.max(result.first_frequency_hz))],
}
print(json.dumps(RESULTS))
