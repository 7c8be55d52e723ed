"""Stiffness and compliance at the tool point against the nonlinear static equilibrium.

Reference (tests/_statics.py): the assembled compliant mechanism's springs solved for the
static equilibrium under a load at the tool point by Newton iterations on Pinocchio's
configuration manifold (the ideal model: constraint virtual joints locked), gravity off. The
central difference ``(u(+eps L) - u(-eps L)) / 2`` of the solved tool deflections must equal
``C_u @ (eps L)``. Tolerance: 1e-7 of the deflection's size (rotations counted as ``L dtheta``,
L the characteristic length); the central difference removes the quadratic term, the measured
error is about 1e-10.

The overall model is the paper's (chain pseudo-inverses), not the mechanism: away from home the
3-RPS and 2RPS+2UPS robots' overall tool compliance departs from the mechanism's by 6e-5 to 4e-4
(:func:`test_overall_model_departs_from_the_mechanism_off_home_for_rps_legs`), as their
frequencies do (``spm-vib check``'s overall-vs-compliant gap); there the equality is asserted
for the compliant and ideal models only.
"""

from __future__ import annotations

import numpy as np
import pytest
from _helpers import ROBOT_NAMES, assembled_poses, robot
from _statics import static_deflection

import spm_vib
from spm_vib.vibration.tool_stiffness import tool_stiffness

TOLERANCE = 1e-7
OVERALL_DEPARTS = ("a3_head", "rps2_ups2")


def _model(name: str, where: str):
    mech = robot(name)
    if where == "home":
        return spm_vib.vibration_model(mech, gravity=np.zeros(3))
    return spm_vib.vibration_model(mech, configuration=assembled_poses(name)[0].config, gravity=np.zeros(3))


def _size(u: np.ndarray, length: float) -> np.ndarray:
    return np.concatenate([u[0:3] * length, u[3:6]])


CASES = [
    (name, kind, where)
    for name in ROBOT_NAMES
    for kind in ("overall", "ideal", "compliant")
    for where in ("home", "workspace")
    if not (kind == "overall" and where == "workspace" and name in OVERALL_DEPARTS)
]


@pytest.mark.parametrize(("name", "kind", "where"), CASES)
def test_tool_compliance_equals_the_static_deflection(name, kind, where):
    error, size = _compliance_error(name, kind, where)
    assert error <= TOLERANCE * size, (error, size)


def test_overall_model_departs_from_the_mechanism_off_home_for_rps_legs():
    for name in OVERALL_DEPARTS:
        error, size = _compliance_error(name, "overall", "workspace")
        assert 1e-6 * size < error < 1e-3 * size, (name, error / size)


def _compliance_error(name: str, kind: str, where: str) -> tuple[float, float]:
    """Largest error of ``C_u L`` against the central difference of the equilibrium, and the
    deflection's size (both with rotations as ``L dtheta``)."""
    model = _model(name, where)
    stiffness = tool_stiffness(model, model=kind)
    rng = np.random.default_rng(7)
    # about 1e-6 m / 1e-6 rad of deflection: moments ~1 N m, forces ~10 N
    load = np.concatenate([rng.standard_normal(3), 10.0 * rng.standard_normal(3)])
    point = model.mechanism.spec.tool_point
    rigid = kind == "ideal"
    plus = static_deflection(model, load, point, rigid_constraints=rigid)
    minus = static_deflection(model, -load, point, rigid_constraints=rigid)
    reference = 0.5 * (plus - minus)
    length = model.mechanism.characteristic_length
    error = np.max(np.abs(_size(stiffness.compliance @ load - reference, length)))
    return float(error), float(np.max(np.abs(_size(reference, length))))


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_softest_translational_direction_deflects_along_itself(name):
    """A force along the softest principal direction deflects the tool along it by |f| / k_min
    (nonlinear equilibrium, compliant model, 1e-6)."""
    model = _model(name, "workspace")
    result = tool_stiffness(model, model="compliant")
    direction = result.translational.directions[:, 0]
    load = np.concatenate([np.zeros(3), 5.0 * direction])
    u = 0.5 * (static_deflection(model, load, model.mechanism.spec.tool_point) - static_deflection(model, -load, model.mechanism.spec.tool_point))
    np.testing.assert_allclose(u[3:6], 5.0 * direction / result.min_translational_stiffness, rtol=0, atol=1e-6 * np.linalg.norm(u[3:6]))


def test_ideal_tricept_is_rigid_in_torsion_and_stiffness_is_the_pseudo_inverse():
    """The Tricept's ideal model (3 DOF) cannot turn about z: the locked-constraint equilibrium
    under a moment about z does not rotate (< 1e-12 rad), the reported rotational stiffness
    about z is infinite, rank 3, and K_u C_u is the projector on the mobility subspace."""
    model = _model("tricept", "home")
    result = tool_stiffness(model, model="ideal")
    assert result.rank == 3
    assert np.isinf(result.rotational.values[-1])
    np.testing.assert_allclose(np.abs(result.rotational.directions[:, -1]), [0, 0, 1], atol=1e-9)
    u = static_deflection(model, np.array([0, 0, 10.0, 0, 0, 0]), model.mechanism.spec.tool_point, rigid_constraints=True)
    assert np.max(np.abs(u)) < 1e-12
    P = result.mobility @ result.mobility.T
    np.testing.assert_allclose(result.stiffness @ result.compliance, P, atol=1e-9)
    overall = tool_stiffness(model, model="overall")
    np.testing.assert_allclose(overall.stiffness @ overall.compliance, np.eye(6), atol=1e-9)
