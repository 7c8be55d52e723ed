"""Write the tutorial notebooks of spm_vib (``notebooks/*.ipynb``) from the sources below.

Each notebook opens with its question (markdown), ends with its answer, and its last cell
stores the key numbers in a JSON-able dict ``RESULTS`` and prints it as JSON on its last line
(``tests/test_notebooks.py`` executes every notebook and checks those numbers against an
independent recomputation).

Run ``python notebooks/build_notebooks.py`` after editing a source; the notebooks are written
without outputs (execute them in Jupyter, or with ``--execute`` to store the outputs).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent

PREAMBLE = """\
%matplotlib inline
import json

import matplotlib.pyplot as plt
import numpy as np

import spm_vib
from spm_vib import DIRECTION_NAMES

np.set_printoptions(precision=4, linewidth=110)


def tidy(matrix):
    # the matrix with round-off residues (below 1e-12 of its largest entry) shown as 0
    return np.where(np.abs(matrix) < 1e-12 * np.abs(matrix).max(), 0.0, matrix)"""

# --- 01 ----------------------------------------------------------------------------------

FOUR_APPLICATIONS = [
    ("md", """\
# 1. The four applications of the paper

**Question.** What does the standard vibration model `M q'' + C q' + K q = F` (Fan et al. 2023,
Eq. 27-38) of each of the paper's four applications look like at its home pose, and what are
its natural frequencies and mode shapes?

The four benchmark robots ship with `spm_vib`: `gough_stewart` (6UPS, application I),
`rps2_ups2` (2RPS+2UPS, II), `a3_head` (3RPS, III) and `tricept` (3UPS+1PU, IV, Table 1).
Coordinates are the platform's `q = [rotation about x, y, z; mass-centre translation along
x, y, z]` (rad, m), so `M`, `K`, `C` mix units block by block (kg m^2 / kg, N m/rad / N/m, ...)."""),
    ("code", PREAMBLE),
    ("code", """\
models = {}
for name in spm_vib.bundled_robot_names():
    robot = spm_vib.load_robot(name)   # assembled at home, wrench reciprocity checked
    models[name] = spm_vib.vibration_model(robot)
    print(f"{name:14s} {robot.spec.description}; {robot.spec.dof} DOF; home {robot.spec.home_pose}")"""),
    ("md", """\
## M, K and C at home

`M` is the platform mass matrix with every link's inertia projected onto the platform (Eq. 21-26),
`K = J^T diag(k) J` and `C = J^T diag(c) J` with `J` the deformation Jacobian of the six
wrenches (actuation and constraint wrenches, Eq. 32-33)."""),
    ("code", """\
def show(name):
    model = models[name]
    print(f"=== {name} ===")
    print("wrenches:", ", ".join(model.wrench_names))
    for label, matrix in (("M", model.M), ("K", model.K), ("C", model.C)):
        print(f"{label} =\\n{tidy(matrix)}")
    modes = model.modes()
    damped = model.damped_modes()
    print("natural frequencies (Hz):", modes.frequencies_hz)
    print("damping ratios:          ", damped.damping_ratio)
    print("ideal model (Hz):        ", model.ideal().modes().frequencies_hz)
    print()

for name in models:
    show(name)"""),
    ("md", """\
## Mode shapes

The first mode of each robot as the six platform components of its unit 2-norm shape
(rotations in rad, translations of the mass centre in m, for a unit modal amplitude)."""),
    ("code", """\
fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharey=True)
for ax, (name, model) in zip(axes.flat, models.items()):
    modes = model.modes()
    ax.bar(range(6), modes.shapes[:, 0], color=["tab:blue"] * 3 + ["tab:orange"] * 3)
    ax.set_xticks(range(6), DIRECTION_NAMES, rotation=30)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_title(f"{name}: mode 1, {modes.frequencies_hz[0]:.1f} Hz")
fig.tight_layout()
plt.show()"""),
    ("md", """\
## Answer

Every robot gets a 6 x 6 symmetric positive definite `M`, `K` and `C` in the platform
coordinates, with six natural frequencies (printed above and below). Symmetric layouts give
repeated frequencies (pairs of tilting and lateral modes). The ideal models (rigid constraints,
actuation stiffness only) have as many modes as the robot has DOFs; for the 6-DOF Gough-Stewart
platform the two models coincide, and for the others the overall model's modes that the
constraints stiffen are added. Where the overall model's first frequency lies below the ideal
model's (the tricept), the first mode deforms constraint wrenches: the chains' constraint
stiffness, not the actuators, limits it."""),
    ("code", """\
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
print(json.dumps(RESULTS))"""),
]

# --- 02 ----------------------------------------------------------------------------------

TRICEPT_EXPERIMENT = [
    ("md", """\
# 2. The Tricept free-vibration experiment (section 4.2)

**Question.** Given an initial platform displacement of 2.4e-7 m along x and 1.5e-8 m along y
(the paper's experiment), how does the Tricept's platform acceleration ring down, what does its
spectrum show, and how does the model's first natural frequency compare with the paper's
measured 63-67 Hz and modelled 72.8 Hz?

The robot is the bundled `tricept` at its typical configuration (passive chain 0.888 m,
platform parallel to the base, tool point at z = 1.2 m), with the damping of its spec
(2000 N s/m or N m s/rad per wrench). Nothing is tuned towards the paper."""),
    ("code", PREAMBLE + """
import scipy.linalg"""),
    ("code", """\
robot = spm_vib.load_robot("tricept")
model = spm_vib.vibration_model(robot)   # home = typical configuration
print("damping per wrench:", {w.name: w.spec.damping for w in robot.wrenches})
modes = model.modes()
damped = model.damped_modes()
print("natural frequencies (Hz):", modes.frequencies_hz)
print("damped frequencies (Hz): ", damped.damped_frequencies_hz, "(0 = over-damped)")
print("damping ratios:          ", damped.damping_ratio)
print("damping coupling ||offdiag(Phi^T C Phi)|| / ||diag||:", modes.damping_coupling)"""),
    ("md", """\
## Free vibration

The initial displacement is a translation of the platform mass centre, `q0 = [0, 0, 0, 2.4e-7,
1.5e-8, 0]`, released at rest, measured from the static equilibrium (gravity and clearance only
shift the equilibrium of this linear model, not the vibration about it).

Two ways to the response:
- *modal*: each mode as a single-DOF oscillator (Eq. 42). Written as `p(t) = a1 exp(l1 t) +
  a2 exp(l2 t)` with `l1,2` the roots of `m l^2 + c l + k = 0`, its second derivative is exact
  for under- and over-damped modes alike. Modal superposition neglects the off-diagonal terms of
  `Phi^T C Phi` (non-proportional damping), small here (coupling above).
- *state space*: the exact solution of the full matrix equation, `s(t + dt) = expm(A dt) s(t)`,
  with the acceleration `M^-1 (-C v - K x)`."""),
    ("code", """\
q0 = np.array([0.0, 0.0, 0.0, 2.4e-7, 1.5e-8, 0.0])   # rad, m
fs, duration = 20_000.0, 0.25                          # Hz, s
t = np.arange(int(fs * duration)) / fs

# modal closed form (Eq. 42 and its derivatives)
m, c, k = modes.modal_mass, modes.modal_damping, modes.modal_stiffness
root = np.sqrt((c**2 - 4 * m * k).astype(complex))
l1, l2 = (-c + root) / (2 * m), (-c - root) / (2 * m)
p0 = np.linalg.solve(modes.shapes, q0)
a1 = (0.0 - l2 * p0) / (l1 - l2)        # zero initial velocity
a2 = p0 - a1
e1, e2 = np.exp(np.outer(l1, t)), np.exp(np.outer(l2, t))
modal_x = modes.shapes @ np.real(a1[:, None] * e1 + a2[:, None] * e2)
modal_a = modes.shapes @ np.real((a1 * l1**2)[:, None] * e1 + (a2 * l2**2)[:, None] * e2)

# the library's modal free response agrees with the closed form (first 50 ms)
early = t <= 0.05
reference = model.free_response(t[early], q0, gravity=False, clearance=False).coordinates
print("closed form vs free_response:", np.max(np.abs(modal_x[:, early] - reference)) / np.max(np.abs(q0)))

# exact state-space propagation of M x'' + C x' + K x = 0
M_inv = np.linalg.inv(model.M)
A = np.block([[np.zeros((6, 6)), np.eye(6)], [-M_inv @ model.K, -M_inv @ model.C]])
step = scipy.linalg.expm(A / fs)
state = np.zeros((t.size, 12))
state[0, :6] = q0
for i in range(1, t.size):
    state[i] = step @ state[i - 1]
exact_x, exact_v = state[:, :6].T, state[:, 6:].T
exact_a = M_inv @ (-model.C @ exact_v - model.K @ exact_x)
print("modal vs exact acceleration (max |diff| / max |a|):",
      np.max(np.abs(modal_a - exact_a)) / np.max(np.abs(exact_a)))"""),
    ("code", """\
fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
for ax, row, label in zip(axes, (3, 4), ("x", "y")):
    ax.plot(t * 1e3, exact_a[row], lw=0.8, label="state space (exact)")
    ax.plot(t * 1e3, modal_a[row], "--", lw=0.8, label="modal superposition")
    ax.set_ylabel(f"acceleration along {label} (m/s$^2$)")
    ax.legend(loc="upper right")
axes[-1].set_xlabel("time (ms)")
axes[-1].set_xlim(0, 60)
fig.suptitle("Tricept platform mass centre, free vibration from the experiment's displacement")
fig.tight_layout()
plt.show()"""),
    ("md", """\
## Spectrum and frequency response

The amplitude spectrum of the acceleration (Hann window, zero-padded FFT), and the analytic
accelerance `H(f) = -w^2 [(K - w^2 M + i w C)^-1]` along x, with the paper's measured band
(63-67 Hz) and its model (72.8 Hz) marked."""),
    ("code", """\
window = np.hanning(t.size)
n_fft = 16 * t.size
frequencies = np.fft.rfftfreq(n_fft, 1.0 / fs)
spectrum = np.abs(np.fft.rfft(exact_a[3] * window, n_fft)) * 2.0 / window.sum()
band = frequencies > 20.0
spectrum_peak_hz = float(frequencies[band][np.argmax(spectrum[band])])

f_axis = np.linspace(1.0, 1500.0, 3000)
accelerance = []
for f in f_axis:
    w = 2 * np.pi * f
    H = np.linalg.inv(model.K - w**2 * model.M + 1j * w * model.C)
    accelerance.append(-(w**2) * H[3, 3])
accelerance = np.abs(np.array(accelerance))

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4))
ax1.plot(frequencies, spectrum)
ax1.set_xlim(0, 1500)
ax1.set_xlabel("frequency (Hz)")
ax1.set_ylabel("|a_x| spectrum (m/s$^2$)")
ax1.set_title(f"acceleration spectrum, peak at {spectrum_peak_hz:.1f} Hz")
ax2.semilogy(f_axis, accelerance)
ax2.set_xlabel("frequency (Hz)")
ax2.set_ylabel("|accelerance x/x| (m/s$^2$ per N)")
ax2.set_title("frequency response function along x")
for ax in (ax1, ax2):
    ax.axvspan(63, 67, color="tab:red", alpha=0.3, label="paper, measured 63-67 Hz")
    ax.axvline(72.8, color="tab:green", ls="--", label="paper, model 72.8 Hz")
    ax.axvline(modes.frequencies_hz[0], color="k", ls=":", label="this model, mode 1")
    ax.legend(fontsize=8)
fig.tight_layout()
plt.show()
print(f"spectrum peak {spectrum_peak_hz:.2f} Hz (resolution {fs / n_fft:.3f} Hz); "
      f"damped first frequency {damped.damped_frequencies_hz[0]:.2f} Hz")"""),
    ("md", """\
## What sets the first frequency

The share of each wrench in the strain energy `k_n (J_n u)^2` of the first (doubly repeated)
mode pair: the lowest modes rock the platform on the passive PU chain, so their frequency is set
by that chain's lateral stiffness `k4 = k5 = 8.31e7 N/m` (Table 1) against a 4.19 kg platform."""),
    ("code", """\
pair = modes.shapes[:, :2]
energy = (model.stiffness[:, None] * (model.J @ pair) ** 2).sum(axis=1)
share = energy / energy.sum()
for name, s, stiffness in zip(model.wrench_names, share, model.stiffness):
    print(f"{name:16s} k = {stiffness:9.3g}  share of mode 1-2 strain energy {100 * s:5.1f} %")
lateral_share = float(share[3] + share[4])
needed = (72.8 / modes.frequencies_hz[0]) ** 2 * model.stiffness[3]
print(f"k4 = k5 would have to be about {needed:.2g} N/m (not {model.stiffness[3]:.3g}) for 72.8 Hz; "
      "we do not change it")"""),
    ("md", """\
## Answer

The acceleration rings down at the first (repeated) natural frequency of the model, about
**488 Hz** (damping ratio about 0.04), with the modes near 824 Hz visible in the spectrum; modal
superposition and the exact state-space solution agree to a few percent (the damping is not
quite proportional; both are printed above). This is **not** the paper's measured 63-67 Hz nor its modelled 72.8 Hz: with
Table 1's stiffnesses the first modes are set almost entirely by the passive chain's lateral
stiffness k4 = k5 = 8.31e7 N/m against a 4.19 kg platform, and no plausible completion of the
geometry the paper leaves open (joint angles, platform thickness) brings that near 73 Hz. We
report the disagreement rather than tune the robot."""),
    ("code", """\
RESULTS = {
    "first_frequency_hz": float(modes.frequencies_hz[0]),
    "frequencies_hz": modes.frequencies_hz.tolist(),
    "first_damped_frequency_hz": float(damped.damped_frequencies_hz[0]),
    "first_damping_ratio": float(damped.damping_ratio[0]),
    "spectrum_peak_hz": spectrum_peak_hz,
    "spectrum_resolution_hz": fs / n_fft,
    "initial_displacement": q0.tolist(),
    "initial_acceleration": exact_a[:, 0].tolist(),
    "modal_vs_exact_acceleration": float(np.max(np.abs(modal_a - exact_a)) / np.max(np.abs(exact_a))),
    "lateral_pu_energy_share_mode_1_2": lateral_share,
    "paper_model_first_frequency_hz": 72.8,
    "paper_measured_first_frequency_hz": [63.0, 67.0],
}
print(json.dumps(RESULTS))"""),
]

# --- 03 ----------------------------------------------------------------------------------

VRI_WORKSPACE = [
    ("md", """\
# 3. The vibration response index over the Tricept's workspace (section 4.3)

**Question.** How does the local VRI (Eq. 51-52) vary over the Tricept's workspace (the tool
point in a 0.05 m square at z = 1.2 m, Fig. 10), how much do gravity and clearance change it
along a straight tool trajectory (Fig. 11), how does it relate to the first natural frequency
(Fig. 12), and how sensitive are the frequency and the VRI to the platform radius, 0.125 to
0.135 m (Fig. 13)? How do our global VRIs (Eq. 55) compare with the paper's?

Settings throughout: overall model, paper deformation rows, unit 2-norm mode shapes, unit
initial conditions (`c1 = c2 = 1`), gravity and clearance included, Eq. 51 with the static
offset subtracted, as printed."""),
    ("code", PREAMBLE + """
from spm_vib.sweep import sweep_design, sweep_poses, workspace_grid

robot = spm_vib.load_robot("tricept")
PAPER_GLOBAL_VRI = {"about_x": 11.6, "about_y": 9.7, "about_z": 7.2, "along_x": 3.7, "along_y": 3.8, "along_z": 2.4}"""),
    ("md", """\
## Fig. 10: local VRI over the workspace

A 21 x 21 grid of tool positions at z = 1.2 m; every pose assembled (warm-started from its
neighbour) and modelled."""),
    ("code", """\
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
plt.show()"""),
    ("code", """\
global_vri = grid.global_vri()
print(f"{'direction':10s} {'ours':>8s} {'paper':>7s}   where (tool x, y in mm)")
for name, (value, index) in global_vri.items():
    print(f"{name:10s} {value:8.3f} {PAPER_GLOBAL_VRI[name]:7.1f}   "
          f"({grid.coordinates['tool_x'][index] * 1e3:6.2f}, {grid.coordinates['tool_y'][index] * 1e3:6.2f})")"""),
    ("md", """\
## Fig. 11: gravity and clearance along a straight trajectory

The tool moves on the diagonal of the square, from (-25, -25) mm to (25, 25) mm at z = 1.2 m,
in 41 steps. The VRI is computed with gravity and clearance, with each alone, and with neither.
The static offsets enter Eq. 51 as `|Phi^T F| / K_jj` (micrometres and microradians here)
against unit initial conditions, so their effect is tiny: it is plotted as a relative change."""),
    ("code", """\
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
print(f"largest relative effect of gravity and clearance on the VRI: {gravity_clearance_effect:.2e}")"""),
    ("md", """\
## Fig. 12: VRI against the first natural frequency

Every grid pose, one panel per direction."""),
    ("code", """\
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
plt.show()"""),
    ("md", """\
## Fig. 13: sensitivity to the platform radius

The robot is rebuilt by the parametric builder for platform radii 0.125 to 0.135 m (Table 1's
`r`; everything else unchanged) and swept along the same trajectory. The paper reports, at
step 0 of its trajectory: first frequency 72.8 -> 73.27 Hz and VRI_x 9.192 -> 10.17; we take
step 0 as the first point of ours, the corner (-25, -25) mm. A VRI_x of 9.2 exceeds the
paper's own global VRI along x (3.7) but not about x (11.6), so the paper's VRI_x here can only
be the rotational one: we compare with `about_x` and show `along_x` as well."""),
    ("code", """\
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
print(f"{'VRI along x':22s} {along_x_step0[0]:10.3f} {along_x_step0[-1]:10.3f} {change(along_x_step0):+7.2f}% |")"""),
    ("md", """\
## Answer

- **Fig. 10.** The local VRI varies smoothly over the square (ranges and the global VRIs, with the
  paper's, are printed below). The rotational indices come out near the paper's (11.6, 9.7, 7.2
  about x, y, z); the translational ones do not (3.7, 3.8, 2.4 along x, y, z in the paper): ours
  are about half along x and y and well above along z, where the single-coordinate z modes give
  translation and rotation the same index. The free-vibration VRI with unit initial conditions
  barely depends on stiffness and depends on the mode-shape scaling and the reference point of
  `q`, neither of which the paper states, so an exact match is not expected.
- **Fig. 11.** Gravity and clearance change the VRI by parts per million only: their static
  offsets are micrometres against unit initial conditions. Visibly different curves cannot come
  from Eq. 51 with these magnitudes.
- **Fig. 12.** The VRI is not a function of the first natural frequency alone (correlations in
  the panel titles and below).
- **Fig. 13.** A larger platform radius raises the first frequency slightly, as in the paper;
  whether the VRI about x follows the paper's rise is printed below (at the time of writing it
  does not: ours falls).

The VRI is not a smooth function of the pose where natural frequencies repeat (the home pose,
by the robot's three-fold symmetry): there the mode shapes, hence the VRI, depend on the
eigen-solver's choice of basis, at the level of 1e-7 to 1e-6 relative."""),
    ("code", """\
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
same = lambda a, b: "same trend as the paper" if a * b > 0 else "opposite trend to the paper"
print(f"r 0.125 -> 0.135 m: first frequency {sensitivity['first_frequency_change_percent']:+.2f} % (paper +0.65 %, "
      f"{same(sensitivity['first_frequency_change_percent'], 0.65)}); VRI about x {sensitivity['vri_about_x_change_percent']:+.2f} % "
      f"(paper VRI_x +10.64 %, {same(sensitivity['vri_about_x_change_percent'], 10.64)})")
print(json.dumps(RESULTS))"""),
]

# --- 04 ----------------------------------------------------------------------------------

YOUR_OWN_ROBOT = [
    ("md", """\
# 4. Your own robot

**Question.** How do I describe a parallel robot of my own (a URDF of its open tree plus a
loop-closure spec, `docs/robot_format.md`), check that the description is right, and get its
vibration modes?

Here the robot is a compact hexapod: the Gough-Stewart platform of application I with a
smaller platform (radius 0.25 m instead of 0.30 m), a lower home height and softer legs. The
parametric builder writes its two files; the spec is then edited as text, as you would edit
your own."""),
    ("code", PREAMBLE + """
import copy
import dataclasses
import shutil
import tempfile
from pathlib import Path

import yaml

from spm_vib.description.builder import build_robot, write_robot
from spm_vib.kinematics import mechanism_kinematics
from spm_vib.sweep import sweep_poses, workspace_grid
from spm_vib.wrench_system import check_wrench_reciprocity"""),
    ("md", """\
## Write the URDF and the spec

`build_robot` takes any top-level parameter of `spm_vib/description/benchmark_parameters.yaml`.
The files go to a temporary folder; the robot is renamed, and its legs made softer (1.2e7 N/m
instead of 2e7) by editing the spec."""),
    ("code", """\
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
print(urdf_path, spec_path, sep="\\n")
print("".join(spec_path.read_text().splitlines(keepends=True)[:30]))"""),
    ("md", """\
## Load and check it

`load_robot` reads both files, resolves every name the spec uses against the URDF, assembles
the home pose (closure residual below 1e-10) and checks that every wrench is reciprocal to its
chain's screws (and an actuation wrench does work on its own joint). Any mistake raises an
error naming the file and the field; for example a misspelt frame:"""),
    ("code", """\
broken = yaml.safe_load(spec_path.read_text())
broken["chains"][0]["closure"]["platform_frame"] = "platform_s7"
broken_path = folder / "broken.yaml"
broken_path.write_text(yaml.safe_dump(broken, sort_keys=False))
try:
    spm_vib.load_robot(broken_path)
except spm_vib.DescriptionError as error:
    print(type(error).__name__, ":", str(error)[:200], "...")"""),
    ("code", """\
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
print(f"{len(targets)} workspace poses: wrenches reciprocal, largest closure residual {max(residuals):.2e}")"""),
    ("md", """\
## Its modes

At home, compared with the bundled Gough-Stewart platform, and its first natural frequency
over the x-y workspace."""),
    ("code", """\
model = spm_vib.vibration_model(robot)
modes = model.modes()
reference = spm_vib.vibration_model(spm_vib.load_robot("gough_stewart")).modes()
print("M =\\n", tidy(model.M), "\\nK =\\n", tidy(model.K))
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
plt.show()"""),
    ("md", """\
## Answer

Write the open tree as a URDF (platform on a floating joint, one branch per chain, spherical
joints left out as point closures) and the spec (chains, closures, the six wrenches with their
stiffness, damping and clearance); `spm_vib.load_robot(path)` then checks names, assembly and
reciprocity, and `vibration_model` gives `M`, `K`, `C` and the modes. The compact hexapod with
softer legs has lower natural frequencies than the bundled platform (printed above)."""),
    ("code", """\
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
print(json.dumps(RESULTS))"""),
]

NOTEBOOKS = {
    "01_four_applications.ipynb": FOUR_APPLICATIONS,
    "02_tricept_experiment.ipynb": TRICEPT_EXPERIMENT,
    "03_vri_workspace.ipynb": VRI_WORKSPACE,
    "04_your_own_robot.ipynb": YOUR_OWN_ROBOT,
}


def notebook(cells: list[tuple[str, str]]) -> nbformat.NotebookNode:
    """A notebook of markdown / code cells, with a Python 3 kernel."""
    nb = new_notebook(cells=[new_markdown_cell(text) if kind == "md" else new_code_cell(text) for kind, text in cells])
    for i, cell in enumerate(nb.cells):
        cell.id = f"cell-{i:02d}"  # deterministic ids: the files only change when a source does
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    return nb


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--execute", action="store_true", help="run each notebook and store its outputs")
    args = parser.parse_args()
    for filename, cells in NOTEBOOKS.items():
        nb = notebook(cells)
        if args.execute:
            from nbclient import NotebookClient

            NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(HERE)}}).execute()
        nbformat.validate(nb)
        nbformat.write(nb, HERE / filename)
        print(HERE / filename)


if __name__ == "__main__":
    main()
