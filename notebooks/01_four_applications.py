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
# # 1. The four applications of the paper
#
# **Question.** What does the standard vibration model `M q'' + C q' + K q = F` (Fan et al. 2023,
# Eq. 27-38) of each of the paper's four applications look like at its home pose, and what are
# its natural frequencies and mode shapes?
#
# The four benchmark robots ship with `spm_vib`: `gough_stewart` (6UPS, application I),
# `rps2_ups2` (2RPS+2UPS, II), `a3_head` (3RPS, III) and `tricept` (3UPS+1PU, IV, Table 1).
# Coordinates are the platform's `q = [rotation about x, y, z; mass-centre translation along
# x, y, z]` (rad, m), so `M`, `K`, `C` mix units block by block (kg m^2 / kg, N m/rad / N/m, ...).

# %%
import json

import matplotlib.pyplot as plt
import numpy as np

import spm_vib
from spm_vib import DIRECTION_NAMES

np.set_printoptions(precision=4, linewidth=110)


def tidy(matrix):
    # the matrix with round-off residues (below 1e-12 of its largest entry) shown as 0
    return np.where(np.abs(matrix) < 1e-12 * np.abs(matrix).max(), 0.0, matrix)


# %%
APPLICATIONS = ("gough_stewart", "rps2_ups2", "a3_head", "tricept")   # the paper's I, II, III, IV
models = {}
for name in APPLICATIONS:
    robot = spm_vib.load_robot(name)   # assembled at home, wrench reciprocity checked
    models[name] = spm_vib.vibration_model(robot)
    print(f"{name:14s} {robot.spec.description}; {robot.spec.dof} DOF; home {robot.spec.home_pose}")


# %% [markdown]
# ## M, K and C at home
#
# `M` is the platform mass matrix with every link's inertia projected onto the platform (Eq. 21-26),
# `K = J^T diag(k) J` and `C = J^T diag(c) J` with `J` the deformation Jacobian of the six
# wrenches (actuation and constraint wrenches, Eq. 32-33).

# %%
def show(name):
    model = models[name]
    print(f"=== {name} ===")
    print("wrenches:", ", ".join(model.wrench_names))
    for label, matrix in (("M", model.M), ("K", model.K), ("C", model.C)):
        print(f"{label} =\n{tidy(matrix)}")
    modes = model.modes()
    damped = model.damped_modes()
    print("natural frequencies (Hz):", modes.frequencies_hz)
    print("damping ratios:          ", damped.damping_ratio)
    print("ideal model (Hz):        ", model.ideal().modes().frequencies_hz)
    print()

for name in models:
    show(name)

# %% [markdown]
# ## Mode shapes
#
# The first mode of each robot as the six platform components of its unit 2-norm shape
# (rotations in rad, translations of the mass centre in m, for a unit modal amplitude).

# %%
fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharey=True)
for ax, (name, model) in zip(axes.flat, models.items()):
    modes = model.modes()
    ax.bar(range(6), modes.shapes[:, 0], color=["tab:blue"] * 3 + ["tab:orange"] * 3)
    ax.set_xticks(range(6), DIRECTION_NAMES, rotation=30)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_title(f"{name}: mode 1, {modes.frequencies_hz[0]:.1f} Hz")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Answer
#
# Every robot gets a 6 x 6 symmetric positive definite `M`, `K` and `C` in the platform
# coordinates, with six natural frequencies (printed above and below). Symmetric layouts give
# repeated frequencies (pairs of tilting and lateral modes). The ideal models (rigid constraints,
# actuation stiffness only) have as many modes as the robot has DOFs; for the 6-DOF Gough-Stewart
# platform the two models coincide, and for the others the overall model's modes that the
# constraints stiffen are added. Where the overall model's first frequency lies below the ideal
# model's (the tricept), the first mode deforms constraint wrenches: the chains' constraint
# stiffness, not the actuators, limits it.

# %%
RESULTS = {
    name: {
        "frequencies_hz": model.modes().frequencies_hz.tolist(),
        "ideal_frequencies_hz": model.ideal().modes().frequencies_hz.tolist(),
        "M_diagonal": np.diag(model.M).tolist(),
        "K_diagonal": np.diag(model.K).tolist(),
        "C_diagonal": np.diag(model.C).tolist(),
    }
    for name, model in models.items()
}
for name, values in RESULTS.items():
    print(f"{name:14s} first natural frequency {values['frequencies_hz'][0]:8.2f} Hz")
print(json.dumps(RESULTS))
