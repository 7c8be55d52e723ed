"""Frequency response functions against a direct harmonic solve and a time integration.

References, written here:

- the direct solve ``u = e_out^T A_out (K - w^2 M + i w C)^-1 A_in^T e_in`` on the platform
  coordinates of the overall model, with the tool-point map ``A = [[I, 0], [-skew(r), I]]``
  built here from Pinocchio's frame placement of the tool and the platform mass centre;
  tolerance 1e-10 relative;
- the steady state of ``M q'' + C q' + K q = A_in^T e_in cos(w t)`` integrated with scipy
  (``solve_ivp``, DOP853, from rest, long enough for the transient to decay below 1e-9): the
  last periods' amplitude and phase of the output, fitted by least squares to ``a cos + b sin``;
  tolerance 1e-5 relative on the complex value.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _helpers import ROBOT_NAMES, robot
from scipy.integrate import solve_ivp

import spm_vib
from spm_vib.vibration.frf import frequency_response

DIRECTIONS = ("about_x", "about_y", "about_z", "along_x", "along_y", "along_z")


def _tool_map(model) -> np.ndarray:
    mech = model.mechanism
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, model.configuration.q)
    tool = data.oMf[mech.tool_frame_id].translation
    com = data.oMi[mech.platform_joint_id].act(mech.model.inertias[mech.platform_joint_id].lever)
    r = mech.robot_axes.T @ (tool - com)
    A = np.eye(6)
    A[3:6, 0:3] = -pin.skew(r)
    return A


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_receptance_and_accelerance_equal_the_direct_harmonic_solve(name):
    model = spm_vib.vibration_model(robot(name))
    A = _tool_map(model)
    for input, output in (("along_x", "along_x"), ("along_z", "about_y"), ("about_x", "along_y")):
        result = frequency_response(model, input=input, output=output)
        e_in, e_out = A.T[:, DIRECTIONS.index(input)], A[DIRECTIONS.index(output)]
        omega = 2 * np.pi * result.frequency_hz
        expected = np.array([e_out @ np.linalg.solve(model.K - w**2 * model.M + 1j * w * model.C, e_in) for w in omega])
        np.testing.assert_allclose(result.values, expected, rtol=1e-10, atol=1e-10 * np.max(np.abs(expected)))
        accelerance = frequency_response(model, input=input, output=output, frf_kind="accelerance", frequency_hz=result.frequency_hz)
        np.testing.assert_allclose(accelerance.values, -(omega**2) * expected, rtol=1e-10, atol=1e-10 * np.max(np.abs(omega**2 * expected)))
    # the axis is refined around every damped natural frequency: >= 10 points in the half-power band
    damped = model.damped_modes()
    for f_d, zeta in zip(damped.damped_frequencies_hz, damped.damping_ratio):
        if f_d > 0:
            assert f_d in result.frequency_hz
            assert np.sum(np.abs(result.frequency_hz - f_d) <= zeta * f_d) >= 10, (f_d, zeta)


@pytest.mark.slow
def test_receptance_equals_the_steady_state_of_a_time_integration():
    model = spm_vib.vibration_model(robot("tricept"))
    A = _tool_map(model)
    f1 = model.damped_modes().damped_frequencies_hz[0]
    frequencies = np.array([0.5 * f1, f1, 1.7 * f1])
    result = frequency_response(model, input="along_x", output="along_x", frequency_hz=frequencies)
    n = 6
    M_inv = np.linalg.inv(model.M)
    e_in, e_out = A.T[:, 3], A[3]
    slowest = np.min(-np.real(np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-M_inv @ model.K, -M_inv @ model.C]]))))
    for f, expected in zip(frequencies, result.values):
        w = 2 * np.pi * f
        t_end = 21.0 / slowest  # the transient has decayed by e^-21 ~ 1e-9
        period = 1.0 / f
        t = np.linspace(t_end - 5 * period, t_end, 400)

        def rhs(time, state, w=w):
            return np.concatenate([state[n:], M_inv @ (e_in * np.cos(w * time) - model.C @ state[n:] - model.K @ state[:n])])

        solution = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * n), t_eval=t, method="DOP853", rtol=1e-11, atol=1e-18)
        u = e_out @ solution.y[:n]
        (a, b), *_ = np.linalg.lstsq(np.column_stack([np.cos(w * t), np.sin(w * t)]), u, rcond=None)
        measured = a - 1j * b  # u = Re(H e^{iwt}) = Re(H) cos - Im(H) sin
        assert abs(measured - expected) < 1e-5 * abs(expected), (f, measured, expected)
