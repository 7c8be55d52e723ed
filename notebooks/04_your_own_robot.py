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
# **Question.** How do I describe a parallel robot of my own (a URDF of its open tree plus a
# loop-closure spec, `docs/robot_format.md`), check that the description is right, and get its
# vibration modes?
#
# Here the robot is a compact hexapod: the Gough-Stewart platform of application I with a
# smaller platform (radius 0.25 m instead of 0.30 m), a lower home height and softer legs. The
# parametric builder writes its two files; the spec is then edited as text, as you would edit
# your own.

# %%
import copy
import dataclasses
import json
import shutil
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import yaml

import spm_vib
from spm_vib import DIRECTION_NAMES
from spm_vib.description.builder import build_robot, write_robot
from spm_vib.kinematics import mechanism_kinematics
from spm_vib.sweep import sweep_poses, workspace_grid
from spm_vib.wrench_system import check_wrench_reciprocity

np.set_printoptions(precision=4, linewidth=110)


def tidy(matrix):
    # the matrix with round-off residues (below 1e-12 of its largest entry) shown as 0
    return np.where(np.abs(matrix) < 1e-12 * np.abs(matrix).max(), 0.0, matrix)

# %% [markdown]
# ## Write the URDF and the spec
#
# `build_robot` takes any top-level parameter of `spm_vib/description/benchmark_parameters.yaml`.
# The files go to a temporary folder; the robot is renamed, and its legs made softer (1.2e7 N/m
# instead of 2e7) by editing the spec.

# %%
PARAMETERS = {"platform_radius": 0.25, "home_height": 0.75}
LEG_STIFFNESS, LEG_DAMPING = 1.2e7, 1500.0   # N/m, N s/m

generated = build_robot("gough_stewart", **PARAMETERS)
spec = copy.deepcopy(generated.spec)
spec.update(name="my_hexapod", urdf="my_hexapod.urdf", description="compact hexapod, 6UPS, 6 DOF (notebook 04)")
for wrench in spec["wrenches"]:
    wrench["stiffness"], wrench["damping"] = LEG_STIFFNESS, LEG_DAMPING
mine = dataclasses.replace(generated, name="my_hexapod", spec=spec)

folder = Path(tempfile.mkdtemp(prefix="spm_vib_"))
urdf_path, spec_path = write_robot(mine, folder)
print(urdf_path, spec_path, sep="\n")
print("".join(spec_path.read_text().splitlines(keepends=True)[:30]))

# %% [markdown]
# ## Load and check it
#
# `load_robot` reads both files, resolves every name the spec uses against the URDF, assembles
# the home pose (closure residual below 1e-10) and checks that every wrench is reciprocal to its
# chain's screws (and an actuation wrench does work on its own joint). Any mistake raises an
# error naming the file and the field; for example a misspelt frame:

# %%
broken = yaml.safe_load(spec_path.read_text())
broken["chains"][0]["closure"]["platform_frame"] = "platform_s7"
broken_path = folder / "broken.yaml"
broken_path.write_text(yaml.safe_dump(broken, sort_keys=False))
try:
    spm_vib.load_robot(broken_path)
except spm_vib.DescriptionError as error:
    print(type(error).__name__, ":", str(error)[:200], "...")

# %%
robot = spm_vib.load_robot(spec_path)
print(robot.name, "-", robot.spec.description)
print("closure residual at home:", robot.home.residual)

# Reciprocity is checked at home by load_robot; check it over the workspace too.
targets, _ = workspace_grid(robot, 3)
q = robot.home.q
residuals = []
for target in targets:
    configuration = spm_vib.assemble(robot, target, initial_q=q)
    q = configuration.q
    check_wrench_reciprocity(mechanism_kinematics(robot, configuration))
    residuals.append(configuration.residual)
print(f"{len(targets)} workspace poses: wrenches reciprocal, largest closure residual {max(residuals):.2e}")

# %% [markdown]
# ## Its modes
#
# At home, compared with the bundled Gough-Stewart platform, and its first natural frequency
# over the x-y workspace.

# %%
model = spm_vib.vibration_model(robot)
modes = model.modes()
reference = spm_vib.vibration_model(spm_vib.load_robot("gough_stewart")).modes()
print("M =\n", tidy(model.M), "\nK =\n", tidy(model.K))
print("my_hexapod    (Hz):", modes.frequencies_hz)
print("gough_stewart (Hz):", reference.frequencies_hz)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4))
ax1.bar(range(6), modes.shapes[:, 0])
ax1.set_xticks(range(6), DIRECTION_NAMES, rotation=30)
ax1.set_title(f"mode 1 at home, {modes.frequencies_hz[0]:.1f} Hz")

N = 9
targets, axes = workspace_grid(robot, N)
result = sweep_poses(robot, targets)
image = ax2.pcolormesh(axes["x"] * 1e3, axes["y"] * 1e3, result.first_frequency_hz.reshape(N, N).T, shading="auto")
fig.colorbar(image, ax=ax2, label="first natural frequency (Hz)")
ax2.set_xlabel("x (mm)")
ax2.set_ylabel("y (mm)")
ax2.set_aspect("equal")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Answer
#
# Write the open tree as a URDF (platform on a floating joint, one branch per chain, spherical
# joints left out as point closures) and the spec (chains, closures, the six wrenches with their
# stiffness, damping and clearance); `spm_vib.load_robot(path)` then checks names, assembly and
# reciprocity, and `vibration_model` gives `M`, `K`, `C` and the modes. The compact hexapod with
# softer legs has lower natural frequencies than the bundled platform (printed above).

# %%
shutil.rmtree(folder)   # the robot's files were in a temporary folder; keep yours somewhere safe

RESULTS = {
    "parameters": PARAMETERS,
    "leg_stiffness": LEG_STIFFNESS,
    "leg_damping": LEG_DAMPING,
    "frequencies_hz": modes.frequencies_hz.tolist(),
    "reference_frequencies_hz": reference.frequencies_hz.tolist(),
    "home_closure_residual": robot.home.residual,
    "workspace_closure_residual": max(residuals),
    "sweep_ok": [result.n_ok, result.n_poses],
    "first_frequency_range_hz": [float(np.min(result.first_frequency_hz)), float(np.max(result.first_frequency_hz))],
}
print(json.dumps(RESULTS))
