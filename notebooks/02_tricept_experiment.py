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
# # 2. The Tricept free-vibration experiment (section 4.2)
#
# **Question.** Given an initial platform displacement of 2.4e-7 m along x and 1.5e-8 m along y
# (the paper's experiment), how does the Tricept's platform acceleration ring down, what does its
# spectrum show, and how does the model's first natural frequency compare with the paper's
# measured 63-67 Hz and modelled 72.8 Hz?
#
# The robot is the bundled `tricept` at its typical configuration (passive chain 0.888 m,
# platform parallel to the base, tool point at z = 1.2 m), with the damping of its spec
# (2000 N s/m or N m s/rad per wrench). Nothing is tuned towards the paper.

# %%
import json

import matplotlib.pyplot as plt
import numpy as np
import scipy.linalg

import spm_vib

np.set_printoptions(precision=4, linewidth=110)

# %%
robot = spm_vib.load_robot("tricept")
model = spm_vib.vibration_model(robot)   # home = typical configuration
print("damping per wrench:", {w.name: w.spec.damping for w in robot.wrenches})
modes = model.modes()
damped = model.damped_modes()
print("natural frequencies (Hz):", modes.frequencies_hz)
print("damped frequencies (Hz): ", damped.damped_frequencies_hz, "(0 = over-damped)")
print("damping ratios:          ", damped.damping_ratio)
print("damping coupling ||offdiag(Phi^T C Phi)|| / ||diag||:", modes.damping_coupling)

# %% [markdown]
# ## Free vibration
#
# The initial displacement is a translation of the platform mass centre, `q0 = [0, 0, 0, 2.4e-7,
# 1.5e-8, 0]`, released at rest, measured from the static equilibrium (gravity and clearance only
# shift the equilibrium of this linear model, not the vibration about it).
#
# Two ways to the response:
# - *modal*: each mode as a single-DOF oscillator (Eq. 42). Written as `p(t) = a1 exp(l1 t) +
#   a2 exp(l2 t)` with `l1,2` the roots of `m l^2 + c l + k = 0`, its second derivative is exact
#   for under- and over-damped modes alike. Modal superposition neglects the off-diagonal terms of
#   `Phi^T C Phi` (non-proportional damping), small here (coupling above).
# - *state space*: the exact solution of the full matrix equation, `s(t + dt) = expm(A dt) s(t)`,
#   with the acceleration `M^-1 (-C v - K x)`.

# %%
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
      np.max(np.abs(modal_a - exact_a)) / np.max(np.abs(exact_a)))

# %%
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
plt.show()

# %% [markdown]
# ## Spectrum and frequency response
#
# The amplitude spectrum of the acceleration (Hann window, zero-padded FFT), and the analytic
# accelerance `H(f) = -w^2 [(K - w^2 M + i w C)^-1]` along x, with the paper's measured band
# (63-67 Hz) and its model (72.8 Hz) marked.

# %%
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
      f"damped first frequency {damped.damped_frequencies_hz[0]:.2f} Hz")

# %% [markdown]
# ## What sets the first frequency
#
# The share of each wrench in the strain energy `k_n (J_n u)^2` of the first (doubly repeated)
# mode pair: the lowest modes rock the platform on the passive PU chain, so their frequency is set
# by that chain's lateral stiffness `k4 = k5 = 8.31e7 N/m` (Table 1) against a 4.19 kg platform.

# %%
pair = modes.shapes[:, :2]
energy = (model.stiffness[:, None] * (model.J @ pair) ** 2).sum(axis=1)
share = energy / energy.sum()
for name, s, stiffness in zip(model.wrench_names, share, model.stiffness):
    print(f"{name:16s} k = {stiffness:9.3g}  share of mode 1-2 strain energy {100 * s:5.1f} %")
lateral_share = float(share[3] + share[4])
needed = (72.8 / modes.frequencies_hz[0]) ** 2 * model.stiffness[3]
print(f"k4 = k5 would have to be about {needed:.2g} N/m (not {model.stiffness[3]:.3g}) for 72.8 Hz; "
      "we do not change it")

# %% [markdown]
# ## Answer
#
# The acceleration rings down at the first (repeated) natural frequency of the model, about
# **488 Hz** (damping ratio about 0.04), with the modes near 824 Hz visible in the spectrum; modal
# superposition and the exact state-space solution agree to a few percent (the damping is not
# quite proportional; both are printed above). This is **not** the paper's measured 63-67 Hz nor its modelled 72.8 Hz: with
# Table 1's stiffnesses the first modes are set almost entirely by the passive chain's lateral
# stiffness k4 = k5 = 8.31e7 N/m against a 4.19 kg platform, and no plausible completion of the
# geometry the paper leaves open (joint angles, platform thickness) brings that near 73 Hz. We
# report the disagreement rather than tune the robot.

# %%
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
print(json.dumps(RESULTS))
