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
# # 3. The vibration response index over the Tricept's workspace (section 4.3)
#
# **Question.** How does the local VRI (Eq. 51-52) vary over the Tricept's workspace (the tool
# point in a 0.05 m square at z = 1.2 m, Fig. 10), how much do gravity and clearance change it
# along a straight tool trajectory (Fig. 11), how does it relate to the first natural frequency
# (Fig. 12), and how sensitive are the frequency and the VRI to the platform radius, 0.125 to
# 0.135 m (Fig. 13)? How do our global VRIs (Eq. 55) compare with the paper's?
#
# Settings throughout: overall model, paper deformation rows, unit 2-norm mode shapes, unit
# initial conditions (`c1 = c2 = 1`), gravity and clearance included, Eq. 51 with the static
# offset subtracted, as printed.

# %%
import json

import matplotlib.pyplot as plt
import numpy as np

import spm_vib
from spm_vib import DIRECTION_NAMES
from spm_vib.sweeps.sweep import sweep_design, sweep_poses, workspace_grid

np.set_printoptions(precision=4, linewidth=110)

robot = spm_vib.load_robot("tricept")
PAPER_GLOBAL_VRI = {"about_x": 11.6, "about_y": 9.7, "about_z": 7.2, "along_x": 3.7, "along_y": 3.8, "along_z": 2.4}

# %% [markdown]
# ## Fig. 10: local VRI over the workspace
#
# A 21 x 21 grid of tool positions at z = 1.2 m; every pose assembled (warm-started from its
# neighbour) and modelled.

# %%
N = 21
targets, axes = workspace_grid(robot, N)
grid = sweep_poses(robot, targets)
print(f"{grid.n_ok} of {grid.n_poses} poses evaluated", grid.failures()[:3])
vri_map = grid.vri.reshape(N, N, 6)          # [tool_x index, tool_y index, direction]
x_mm, y_mm = axes["tool_x"] * 1e3, axes["tool_y"] * 1e3

fig, panels = plt.subplots(2, 3, figsize=(13, 7))
for k, (ax, name) in enumerate(zip(panels.flat, DIRECTION_NAMES)):
    image = ax.pcolormesh(x_mm, y_mm, vri_map[:, :, k].T, shading="auto", cmap="viridis")
    value, index = grid.global_vri()[name]
    ax.plot(grid.coordinates["tool_x"][index] * 1e3, grid.coordinates["tool_y"][index] * 1e3, "r*", ms=10)
    ax.set_title(f"VRI {name} (max {value:.3f})")
    ax.set_xlabel("tool x (mm)")
    ax.set_ylabel("tool y (mm)")
    ax.set_aspect("equal")
    fig.colorbar(image, ax=ax)
fig.tight_layout()
plt.show()

# %%
global_vri = grid.global_vri()
print(f"{'direction':10s} {'ours':>8s} {'paper':>7s}   where (tool x, y in mm)")
for name, (value, index) in global_vri.items():
    print(f"{name:10s} {value:8.3f} {PAPER_GLOBAL_VRI[name]:7.1f}   "
          f"({grid.coordinates['tool_x'][index] * 1e3:6.2f}, {grid.coordinates['tool_y'][index] * 1e3:6.2f})")

# %% [markdown]
# ## Fig. 11: gravity and clearance along a straight trajectory
#
# The tool moves on the diagonal of the square, from (-25, -25) mm to (25, 25) mm at z = 1.2 m,
# in 41 steps. The VRI is computed with gravity and clearance, with each alone, and with neither.
# The static offsets enter Eq. 51 as `|Phi^T F| / K_jj` (micrometres and microradians here)
# against unit initial conditions, so their effect is tiny: it is plotted as a relative change.

# %%
steps = np.linspace(0.0, 1.0, 41)
lower, upper = robot.spec.workspace["tool_x"]
start, end = np.array([lower, lower]), np.array([upper, upper])
trajectory = [{"tool_x": float(p[0]), "tool_y": float(p[1]), "tool_z": 1.2} for p in start + np.outer(steps, end - start)]
cases = {(g, c): sweep_poses(robot, trajectory, gravity=g, clearance=c) for g in (True, False) for c in (True, False)}
neither = cases[(False, False)].vri

fig, panels = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
for k, (ax, name) in enumerate(zip(panels.flat, DIRECTION_NAMES)):
    for (g, c), result in cases.items():
        if (g, c) == (False, False):
            continue
        label = " + ".join(n for n, on in (("gravity", g), ("clearance", c)) if on)
        ax.plot(range(len(trajectory)), (result.vri[:, k] - neither[:, k]) / neither[:, k] * 1e6, label=label)
    ax.set_title(f"VRI {name}: {neither[0, k]:.3f} at step 0 without either")
    ax.set_ylabel("change (parts per million)")
panels[0, 0].legend()
for ax in panels[1]:
    ax.set_xlabel("trajectory step")
fig.tight_layout()
plt.show()
gravity_clearance_effect = float(np.max(np.abs(cases[(True, True)].vri - neither) / neither))
print(f"largest relative effect of gravity and clearance on the VRI: {gravity_clearance_effect:.2e}")

# %% [markdown]
# ## Fig. 12: VRI against the first natural frequency
#
# Every grid pose, one panel per direction.

# %%
ok = grid.ok
fig, panels = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
correlation = {}
for k, (ax, name) in enumerate(zip(panels.flat, DIRECTION_NAMES)):
    ax.plot(grid.first_frequency_hz[ok], grid.vri[ok, k], ".", ms=4)
    correlation[name] = float(np.corrcoef(grid.first_frequency_hz[ok], grid.vri[ok, k])[0, 1])
    ax.set_title(f"{name} (correlation {correlation[name]:+.2f})")
    ax.set_ylabel("local VRI")
for ax in panels[1]:
    ax.set_xlabel("first natural frequency (Hz)")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Fig. 13: sensitivity to the platform radius
#
# The robot is rebuilt by the parametric builder for platform radii 0.125 to 0.135 m (Table 1's
# `r`; everything else unchanged) and swept along the same trajectory. The paper reports, at
# step 0 of its trajectory: first frequency 72.8 -> 73.27 Hz and VRI_x 9.192 -> 10.17; we take
# step 0 as the first point of ours, the corner (-25, -25) mm. A VRI_x of 9.2 exceeds the
# paper's own global VRI along x (3.7) but not about x (11.6), so the paper's VRI_x here can only
# be the rotational one: we compare with `about_x` and show `along_x` as well.

# %%
radii = [0.125, 0.1275, 0.13, 0.1325, 0.135]
design = sweep_design("tricept", "platform_radius", radii, targets_fn=lambda mechanism: trajectory)
fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(14, 4))
for radius, result in zip(design.values, design):
    ax1.plot(result.first_frequency_hz, label=f"r = {radius} m")
    ax2.plot(result.vri_of("about_x"))
    ax3.plot(result.vri_of("along_x"))
for ax, title in zip((ax1, ax2, ax3), ("first natural frequency (Hz)", "VRI about x", "VRI along x")):
    ax.set_title(title)
    ax.set_xlabel("trajectory step")
ax1.legend()
fig.tight_layout()
plt.show()

def change(values):
    return 100.0 * (values[-1] - values[0]) / values[0]

f_step0 = [float(r.first_frequency_hz[0]) for r in design]
about_x_step0 = [float(r.vri_of("about_x")[0]) for r in design]
along_x_step0 = [float(r.vri_of("along_x")[0]) for r in design]
print(f"{'':22s} {'r = 0.125':>10s} {'r = 0.135':>10s} {'change':>8s} | paper: 0.125 -> 0.135, change")
print(f"{'first frequency (Hz)':22s} {f_step0[0]:10.3f} {f_step0[-1]:10.3f} {change(f_step0):+7.2f}% | 72.8 -> 73.27, {change([72.8, 73.27]):+.2f}%")
print(f"{'VRI about x':22s} {about_x_step0[0]:10.3f} {about_x_step0[-1]:10.3f} {change(about_x_step0):+7.2f}% | 9.192 -> 10.17, {change([9.192, 10.17]):+.2f}%")
print(f"{'VRI along x':22s} {along_x_step0[0]:10.3f} {along_x_step0[-1]:10.3f} {change(along_x_step0):+7.2f}% |")

# %% [markdown]
# ## Answer
#
# - **Fig. 10.** The local VRI varies smoothly over the square (ranges and the global VRIs, with the
#   paper's, are printed below). The rotational indices come out near the paper's (11.6, 9.7, 7.2
#   about x, y, z); the translational ones do not (3.7, 3.8, 2.4 along x, y, z in the paper): ours
#   are about half along x and y and well above along z, where the single-coordinate z modes give
#   translation and rotation the same index. The free-vibration VRI with unit initial conditions
#   barely depends on stiffness and depends on the mode-shape scaling and the reference point of
#   `q`, neither of which the paper states, so an exact match is not expected.
# - **Fig. 11.** Gravity and clearance change the VRI by parts per million only: their static
#   offsets are micrometres against unit initial conditions. Visibly different curves cannot come
#   from Eq. 51 with these magnitudes.
# - **Fig. 12.** The VRI is not a function of the first natural frequency alone (correlations in
#   the panel titles and below).
# - **Fig. 13.** A larger platform radius raises the first frequency slightly, as in the paper;
#   whether the VRI about x follows the paper's rise is printed below (at the time of writing it
#   does not: ours falls).
#
# The VRI is not a smooth function of the pose where natural frequencies repeat (the home pose,
# by the robot's three-fold symmetry): there the mode shapes, hence the VRI, depend on the
# eigen-solver's choice of basis, at the level of 1e-7 to 1e-6 relative.

# %%
sensitivity = {
    "radii_m": radii,
    "first_frequency_hz_step0": f_step0,
    "vri_about_x_step0": about_x_step0,
    "vri_along_x_step0": along_x_step0,
    "first_frequency_change_percent": change(f_step0),
    "vri_about_x_change_percent": change(about_x_step0),
    "vri_along_x_change_percent": change(along_x_step0),
    "paper": {"first_frequency_hz": [72.8, 73.27], "vri_x": [9.192, 10.17],
              "first_frequency_change_percent": change([72.8, 73.27]), "vri_x_change_percent": change([9.192, 10.17])},
}
RESULTS = {
    "grid_n": N,
    "tool_z": 1.2,
    "n_ok": grid.n_ok,
    "global_vri": {name: {"value": value, "tool_x": float(grid.coordinates["tool_x"][index]),
                          "tool_y": float(grid.coordinates["tool_y"][index])}
                   for name, (value, index) in global_vri.items()},
    "paper_global_vri": PAPER_GLOBAL_VRI,
    "vri_range_over_grid": {name: [float(np.min(grid.vri[ok, k])), float(np.max(grid.vri[ok, k]))]
                            for k, name in enumerate(DIRECTION_NAMES)},
    "first_frequency_range_hz": [float(np.min(grid.first_frequency_hz[ok])), float(np.max(grid.first_frequency_hz[ok]))],
    "gravity_clearance_max_relative_effect": gravity_clearance_effect,
    "vri_first_frequency_correlation": correlation,
    "trajectory": {"start": trajectory[0], "end": trajectory[-1], "steps": len(trajectory)},
    "radius_sensitivity": sensitivity,
}

print("global VRI, ours / paper:", ", ".join(f"{n} {v['value']:.2f} / {PAPER_GLOBAL_VRI[n]}" for n, v in RESULTS["global_vri"].items()))
print("variation over the square (%):", ", ".join(f"{n} {100 * (b / a - 1):.1f}" for n, (a, b) in RESULTS["vri_range_over_grid"].items()))
print(f"gravity and clearance change the VRI by at most {gravity_clearance_effect:.1e} (relative)")


def same(a, b):
    return "same trend as the paper" if a * b > 0 else "opposite trend to the paper"


print(f"r 0.125 -> 0.135 m: first frequency {sensitivity['first_frequency_change_percent']:+.2f} % (paper +0.65 %, "
      f"{same(sensitivity['first_frequency_change_percent'], 0.65)}); VRI about x {sensitivity['vri_about_x_change_percent']:+.2f} % "
      f"(paper VRI_x +10.64 %, {same(sensitivity['vri_about_x_change_percent'], 10.64)})")
print(json.dumps(RESULTS))
