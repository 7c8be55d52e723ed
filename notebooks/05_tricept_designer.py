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
# # 5. Designing the Tricept: where it is soft, what limits its first mode, what to stiffen
#
# **Question.** At its typical configuration, where is the Tricept (Table 1 of the paper, the
# bundled `tricept`) softest at the tool, which spring limits its first natural frequency,
# which spring should a designer stiffen first, and by how much does the first frequency rise
# per unit of added stiffness? How does the tool respond to a harmonic force?
#
# Tools used: `spm_vib.vibration.tool_stiffness` (`spm-vib stiffness`), `modal_energy`
# (`spm-vib modes --energy`), `sensitivity` (`spm-vib sensitivity`) and `frf` (`spm-vib frf`).
# Model: the overall model of the paper (for the Tricept it equals the compliant one at this
# pose, README), at home: passive chain 0.888 m, platform level, tool point 0.312 m above the
# platform centre, at z = 1.2 m. Tool-point quantities are in the robot axes at the tool point,
# order `about_x ... along_z`: deflection `[rotation (rad); translation (m)]`, load
# `[moment (N m); force (N)]` (docs/conventions.md).

# %%
import json

import matplotlib.pyplot as plt
import numpy as np
import scipy.optimize
import yaml

import spm_vib
from spm_vib.description.catalog import robot_spec_path
from spm_vib.vibration.frf import frequency_response
from spm_vib.vibration.modal_energy import modal_energy
from spm_vib.vibration.parameters import parametrised_model
from spm_vib.vibration.sensitivity import sensitivity
from spm_vib.vibration.tool_stiffness import tool_stiffness

np.set_printoptions(precision=4, linewidth=110)


def tidy(values):
    # round-off residues (below 1e-12 of the largest entry) shown as 0
    values = np.asarray(values, dtype=float)
    return np.where(np.abs(values) < 1e-12 * np.abs(values).max(), 0.0, values) + 0.0


robot = spm_vib.load_robot("tricept")
model = spm_vib.vibration_model(robot)
modes = model.modes()
names = model.wrench_names
print("wrench springs:", {n: f"{k:.3g}" for n, k in zip(names, model.stiffness)})
print("natural frequencies (Hz):", modes.frequencies_hz)

# %% [markdown]
# ## 1. Where is it softest? Stiffness at the tool
#
# The tool compliance `C_u` (6 x 6, `u = C_u L`) and its principal stiffnesses: under a pure
# force (the tool free to turn; the force-to-translation block) and under a pure moment (free
# to translate), softest first.

# %%
tool = tool_stiffness(model, model="overall")
print("tool compliance C_u (rad/(N m), rad/N, m/(N m), m/N):")
print(tidy(tool.compliance))
for label, principal, unit in (("translational", tool.translational, "N/m"), ("rotational", tool.rotational, "N m/rad")):
    for value, direction in zip(principal.values, principal.directions.T):
        print(f"{label:13s} {value:10.4g} {unit:8s} along {tidy(np.round(direction, 4))}")
ideal_tool = tool_stiffness(model, model="ideal")
print(f"ideal model (rigid PU chain): softest translational {ideal_tool.min_translational_stiffness:.4g} N/m, rank {ideal_tool.rank}")

# Which springs take a lateral tool force? Strain-energy shares of the static deflection.
load = np.array([0.0, 0.0, 0.0, 100.0, 0.0, 0.0])   # 100 N along x at the tool
q_static = np.linalg.solve(model.K, tool.point.generalised_force(load))
static_share = model.stiffness * (model.J @ q_static) ** 2 / (q_static @ model.K @ q_static)
deflection = tool.deflection(load)
print(f"100 N along x at the tool: {deflection[3] * 1e6:.3f} um along x and {deflection[1] * 1e6:.3f} urad about y")
for name, share in zip(names, static_share):
    print(f"  {name:16s} {100 * share:6.2f} % of the strain energy")

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4))
x = np.arange(3)
for k, (label, stiff) in enumerate((("overall", tool), ("ideal (PU chain rigid)", ideal_tool))):
    ax1.bar(x + (k - 0.5) * 0.38, stiff.translational.values, 0.38, label=label)
ax1.set_xticks(x, ["softest", "middle", "stiffest"])
ax1.set_ylabel("principal translational stiffness (N/m)")
ax1.set_title("at the tool: soft sideways, stiff along z")
ax1.legend()
ax2.bar(range(len(names)), 100 * static_share)
ax2.set_xticks(range(len(names)), names, rotation=30, ha="right")
ax2.set_ylabel("share of strain energy (%)")
ax2.set_title("who deflects under 100 N along x at the tool")
fig.tight_layout()
plt.show()

# %% [markdown]
# The tool is about twelve times softer sideways (x, y: equal by the robot's symmetry, so any
# pair of orthogonal horizontal directions is principal) than along z. A sideways force at the
# tool, 0.312 m above the platform, mostly *tilts* the platform (26 urad per 100 N, against
# 8.6 um of sideways give): it is carried by the actuators (98 % of the strain energy), not by
# the passive chain, and with that chain rigid (ideal model) the sideways stiffness barely
# changes. Stiffening the actuators is what makes the tool stiffer sideways.
#
# ## 2. Which spring limits the first mode? Modal strain-energy shares
#
# For each mode, the share `e_n = k_n (J_n phi)^2 / phi^T K phi` of each spring in its strain
# energy, and the kinetic-energy share of each body. The shares are the logarithmic
# derivatives `d ln w^2 / d ln k_n`: a spring with 97 % of a mode's strain energy sets
# 97 % of that mode's `w^2`. Modes 1-2 (and 5-6) are a repeated pair: how the energy splits
# between the two depends on the basis chosen for the pair, the sum over the pair does not.

# %%
energy = modal_energy(model, model="overall")
print(f"{'strain energy (%)':18s}" + "".join(f"  mode {i + 1} {f:6.1f} Hz" for i, f in enumerate(energy.frequencies_hz)))
for name, row in zip(energy.wrench_names, energy.strain):
    print(f"{name:18s}" + "".join(f"{100 * v:17.2f}" for v in tidy(row)))
print(f"{'kinetic energy (%)':18s}")
for name, row in zip(energy.body_names, energy.kinetic):
    print(f"{name:18s}" + "".join(f"{100 * v:17.2f}" for v in tidy(row)))
pair_share = energy.strain[:, 0:2].sum(axis=1) / 2.0   # the pair's strain energy, split by spring
lateral = [names.index("leg4_force_u1"), names.index("leg4_force_u2")]
print(f"modes 1-2 together: {100 * pair_share[lateral].sum():.2f} % in the PU chain's two lateral springs (k4, k5)")

fig, ax = plt.subplots(figsize=(10, 4))
bottom = np.zeros(energy.strain.shape[1])
for name, row in zip(energy.wrench_names, energy.strain):
    ax.bar(range(1, 7), 100 * row, bottom=bottom, label=name)
    bottom += 100 * row
ax.set_xticks(range(1, 7), [f"mode {i + 1}\n{f:.0f} Hz" for i, f in enumerate(energy.frequencies_hz)])
ax.set_ylabel("share of modal strain energy (%)")
ax.set_title("which spring each mode deforms")
ax.legend(bbox_to_anchor=(1.01, 1.0), loc="upper left")
fig.tight_layout()
plt.show()

# %% [markdown]
# The first pair rocks the platform sideways on the passive PU chain: mode 1 lives in one
# lateral spring of the U joint (`leg4_force_u2`, 97 %), mode 2 in the other (`leg4_force_u1`).
# The z mode (3) is the three actuators in equal parts, the twist about z (4) the PU chain's
# torsion spring alone.
#
# ## 3. Which spring to stiffen first, and by how much the first frequency rises
#
# `sensitivity` gives the analytic derivative of every natural frequency with respect to every
# stiffness, damping and body mass, `d(w^2)/dk_n = (J_n phi)^2` for a mass-normalised mode.
# In a repeated pair it gives the *one-sided* derivatives for an increase of the parameter
# (the eigenvalues of the derivative projected on the pair), ascending.

# %%
sens = sensitivity(model, model="overall")
stiffness_rows = [sens.row(f"stiffness:{n}") for n in names]
print("repeated eigenspaces (0-based modes):", sens.repeated)
print(f"{'d f / d k (Hz per N/m or per N m/rad)':40s}" + "".join(f"{'mode ' + str(i + 1):>11s}" for i in range(6)))
for name, row in zip(names, stiffness_rows):
    print(f"{name:40s}" + "".join(f"{v:11.3g}" for v in tidy(sens.d_frequency_hz[row])))
print("relative, (k / f) df/dk (half the strain-energy share for a single mode):")
for name, row in zip(names, stiffness_rows):
    print(f"{name:40s}" + "".join(f"{v:11.3f}" for v in tidy(sens.relative_frequency[row])))

# %% [markdown]
# Stiffening `leg4_force_u2` *alone* raises only one mode of the first pair (the one it holds,
# at 2.86e-6 Hz per N/m); the other stays at 488 Hz, so the *first* frequency does not move
# (the smaller one-sided derivative, about 0). The two lateral springs must be stiffened
# together. For `k4 = k5 = k_lat` raised together the pair stays repeated, and its derivative
# is the eigenvalue of the pair's projected derivative `Phi^T (J_4^T J_4 + J_5^T J_5) Phi`:

# %%
mass_modes = model.modes(normalisation="mass")
pair = mass_modes.shapes[:, 0:2]
projected = sum(np.outer(pair.T @ model.J[i], pair.T @ model.J[i]) for i in lateral)
w1 = mass_modes.omega[0]
d_f1_lateral = float(np.min(np.linalg.eigvalsh(projected))) / (2 * w1) / (2 * np.pi)
print(f"d f1 / d k_lat = {d_f1_lateral:.4g} Hz per N/m (both lateral springs together), "
      f"{d_f1_lateral * 1e6:.3f} Hz per 1e6 N/m; relative {d_f1_lateral * model.stiffness[lateral[0]] / modes.frequencies_hz[0]:.3f}")

# %% [markdown]
# ### Check: finite differences through a reloaded robot
#
# The spec of the bundled Tricept is read, the lateral stiffnesses changed, the robot reloaded
# and re-assembled at home, and its frequencies computed again: a central difference for both
# lateral springs together (the pair stays repeated), a forward difference for `leg4_force_u2`
# alone (it splits the pair, whose sorted frequencies then move by the one-sided derivatives).

# %%
spec_path = robot_spec_path("tricept")
SPEC = yaml.safe_load(spec_path.read_text())
URDF = (spec_path.parent / SPEC["urdf"]).read_text()


def frequencies_with(factors):
    """Natural frequencies (Hz) of the Tricept reloaded with the named wrenches' stiffness scaled."""
    spec = yaml.safe_load(yaml.safe_dump(SPEC))
    for wrench in spec["wrenches"]:
        wrench["stiffness"] = float(wrench["stiffness"]) * factors.get(wrench["name"], 1.0)
    return spm_vib.vibration_model(spm_vib.load_description(URDF, spec, source="tricept, stiffened")).modes().frequencies_hz


k_lat = float(model.stiffness[lateral[0]])
eps = 1e-5
up = frequencies_with({"leg4_force_u1": 1 + eps, "leg4_force_u2": 1 + eps})
down = frequencies_with({"leg4_force_u1": 1 - eps, "leg4_force_u2": 1 - eps})
fd_f1_lateral = float((up[0] - down[0]) / (2 * eps * k_lat))
forward = (frequencies_with({"leg4_force_u2": 1 + eps}) - modes.frequencies_hz) / (eps * k_lat)
one_sided = sens.d_frequency_hz[sens.row("stiffness:leg4_force_u2")]
print(f"both lateral springs: analytic {d_f1_lateral:.6e}, central difference {fd_f1_lateral:.6e} Hz per N/m "
      f"(relative gap {abs(fd_f1_lateral / d_f1_lateral - 1):.1e})")
print("leg4_force_u2 alone, modes 1-2: analytic one-sided", one_sided[0:2], "forward difference", forward[0:2])

# %% [markdown]
# ### How far does it go?
#
# Stiffening the lateral springs raises the first pair until it meets the z mode (564 Hz, the
# actuators'), which then becomes the first mode. The frequencies against the lateral stiffness,
# exact (the model's matrices are linear in the stiffnesses at a fixed configuration), with the
# linear prediction of the derivative:

# %%
parts = parametrised_model(model, model="overall")
scales = np.linspace(0.5, 2.5, 81)


def frequencies_scaled(s):
    # natural frequencies (Hz) with both lateral stiffnesses scaled by s, from the linear matrices
    stiffness = parts.stiffness.copy()
    stiffness[lateral] *= s
    M, K, _ = parts.matrices(stiffness=stiffness)
    return np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2 * np.pi)


def pair_frequency(s):
    # the first pair's frequency: f1 while f1 = f2, else f2 (the z mode has gone below it)
    f = frequencies_scaled(s)
    return f[0] if f[1] - f[0] < 1e-9 * f[0] else f[1]


curves = np.array([frequencies_scaled(s) for s in scales])
first = curves[:, 0]
crossing = scipy.optimize.brentq(lambda s: pair_frequency(s) - modes.frequencies_hz[2], 1.0, scales[-1], xtol=1e-12)
print(f"the first pair reaches the z mode ({modes.frequencies_hz[2]:.2f} Hz) at k_lat = {crossing:.3f} x {k_lat:.3g} N/m "
      f"= {crossing * k_lat:.3g} N/m; beyond it the actuators limit the first mode")

fig, ax = plt.subplots(figsize=(9, 4.5))
ax.plot(scales * k_lat, curves, color="0.7", lw=1)
ax.plot(scales * k_lat, first, "k", lw=2, label="first natural frequency")
ax.plot(scales * k_lat, modes.frequencies_hz[0] + d_f1_lateral * (scales - 1) * k_lat, "r--", label="linear, analytic d f1 / d k_lat")
ax.axvline(k_lat, color="tab:blue", ls=":", label="Table 1: 8.31e7 N/m")
ax.axvline(crossing * k_lat, color="tab:green", ls=":", label="the z mode takes over")
ax.set_xlabel("lateral stiffness of the PU chain, k4 = k5 (N/m)")
ax.set_ylabel("natural frequency (Hz)")
ax.set_ylim(300, 1000)
ax.legend(loc="lower right")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## 4. Frequency response at the tool
#
# The receptance from a force at the tool to the tool's displacement, along x and along z,
# magnitude and phase, on a log axis refined at the damped natural frequencies (dashed). At
# 0 Hz the receptance is the static tool compliance of section 1.

# %%
responses = {d: frequency_response(model, input=d, output=d, frf_kind="receptance") for d in ("along_x", "along_z")}
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
for d, response in responses.items():
    ax1.loglog(response.frequency_hz, response.magnitude, label=f"{d} / {d}")
    ax2.semilogx(response.frequency_hz, np.degrees(response.phase))
damped = model.damped_modes()
for f_d, over in zip(damped.damped_frequencies_hz, damped.overdamped):
    if not over:
        for ax in (ax1, ax2):
            ax.axvline(f_d, color="0.6", ls="--", lw=0.8)
ax1.set_ylabel("|receptance| (m/N)")
ax1.legend()
ax2.set_ylabel("phase (deg)")
ax2.set_xlabel("frequency (Hz)")
fig.suptitle("Tricept tool-point receptance (dashed: damped natural frequencies)")
fig.tight_layout()
plt.show()

tool_motion = tool.point.A @ modes.shapes   # tool-point [rotation; translation] per unit modal amplitude
print("tool translation per rad of tilt, modes 1, 2 (m/rad):", tidy(np.linalg.norm(tool_motion[3:6, 0:2], axis=0) / np.linalg.norm(tool_motion[0:3, 0:2], axis=0)))
print("platform mass centre's translation per rad of tilt, modes 1, 2 (m/rad):", tidy(np.linalg.norm(modes.shapes[3:6, 0:2], axis=0) / np.linalg.norm(modes.shapes[0:3, 0:2], axis=0)))
x_response = responses["along_x"]
peak = int(np.argmax(x_response.magnitude))
static = frequency_response(model, input="along_x", output="along_x", frequency_hz=np.array([0.0])).values[0]
print(f"along x: peak {x_response.magnitude[peak]:.4g} m/N at {x_response.frequency_hz[peak]:.2f} Hz, "
      f"{x_response.magnitude[peak] / abs(static):.1f} x the static compliance {static.real:.4g} m/N "
      f"(tool compliance C_u[along_x, along_x] = {tool.compliance[3, 3]:.4g} m/N)")
samples_hz = np.array([50.0, 300.0, 488.0, 600.0, 824.0, 1500.0])
samples = frequency_response(model, input="along_x", output="along_x", frequency_hz=samples_hz).values

# %% [markdown]
# ## Answer
#
# - **Softest at the tool: sideways.** 1.16e7 N/m along any horizontal direction against
#   1.40e8 N/m along z; 1.08e6 N m/rad about horizontal axes. A sideways tool force tilts the
#   platform about the tool's 0.312 m lever and is carried by the actuators (98 % of the strain
#   energy): to make the tool stiffer sideways, stiffen the actuators.
# - **The first mode (488 Hz, a repeated pair) is limited by the passive PU chain's lateral
#   stiffness** `k4 = k5 = 8.31e7 N/m`: 97 % of the pair's strain energy; the actuators hold
#   under 3 %.
# - **To raise the first frequency, stiffen the two lateral springs of the PU chain together**
#   (one alone does not: the other mode of the pair stays at 488 Hz). The first frequency then
#   rises by 2.86e-6 Hz per N/m, 2.86 Hz per 1e6 N/m of added lateral stiffness (0.49 % per 1 %
#   of stiffness), as a central difference through the reloaded robot confirms, until, at 1.35
#   times Table 1's value (1.12e8 N/m), the first pair reaches the 564 Hz z mode: from there
#   the actuators (a third of that mode's strain energy each) limit the first frequency too.
# - **At the tool, along x, the response peaks near the 824 Hz pair, not at 488 Hz**: the first
#   pair rocks the platform about an axis close to the tool (3 cm of tool travel per radian of
#   tilt, against 28 cm at the platform's mass centre), so a force at the tool hardly excites
#   it. The receptance at 0 Hz is the static tool compliance, 8.65e-8 m/N.

# %%
RESULTS = {
    "frequencies_hz": modes.frequencies_hz.tolist(),
    "tool": {
        "point": tool.point.point.tolist(),
        "compliance": tool.compliance.tolist(),
        "translational_stiffness": tool.translational.values.tolist(),
        "stiffest_translational_direction": tool.translational.directions[:, 2].tolist(),
        "rotational_stiffness": tool.rotational.values.tolist(),
        "load": load.tolist(),
        "deflection": deflection.tolist(),
        "static_strain_share": static_share.tolist(),
    },
    "energy": {
        "wrench_names": list(energy.wrench_names),
        "strain_mode_1_2_sum": energy.strain[:, 0:2].sum(axis=1).tolist(),
        "strain_mode_3": energy.strain[:, 2].tolist(),
        "strain_mode_4": energy.strain[:, 3].tolist(),
        "lateral_share_modes_1_2": float(pair_share[lateral].sum()),
    },
    "sensitivity": {
        "repeated": [list(c) for c in sens.repeated],
        "d_frequency_hz_per_stiffness": {n: sens.d_frequency_hz[row].tolist() for n, row in zip(names, stiffness_rows)},
        "d_f1_both_lateral": d_f1_lateral,
        "d_f1_both_lateral_central_difference": fd_f1_lateral,
        "leg4_force_u2_forward_difference_modes_1_2": forward[0:2].tolist(),
        "lateral_scale_where_the_z_mode_takes_over": crossing,
    },
    "frf": {
        "input": "along_x",
        "output": "along_x",
        "samples_hz": samples_hz.tolist(),
        "samples_real": samples.real.tolist(),
        "samples_imag": samples.imag.tolist(),
        "static": float(static.real),
        "peak_hz": float(x_response.frequency_hz[peak]),
    },
}
print(json.dumps(RESULTS))
