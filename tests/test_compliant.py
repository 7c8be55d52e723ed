"""The compliant (virtual-joint) model against Pinocchio models built independently, joint by joint.

Reference (tests/_handmade.py): the compliant mechanism assembled with ``pin.Model.addJoint``
from geometry written in the test (a translational 3-UPU, a 3-RPS with unequal legs) or from the
numbers of benchmark_parameters.yaml (the Gough-Stewart), closed by Pinocchio's own constraint
models, linearised on the closure null space. Tolerances: frequencies 1e-9 relative; static
energies ``F^T K^-1 F`` of gravity and clearance 1e-9 relative.
"""

from __future__ import annotations

import _handmade
import numpy as np
import pytest

import spm_vib
from spm_vib.checks.cross_checks import COMPLIANT_GAP_WARNING, compliant_gaps, run_checks

TOLERANCE = 1e-9
HANDMADE = {"upu3": _handmade.upu3, "rps3": _handmade.rps3}


@pytest.fixture(scope="module")
def handmade_robots(tmp_path_factory):
    """The hand-written robots, loaded by spm_vib from the URDF and spec the test writes."""
    root = tmp_path_factory.mktemp("handmade")
    robots = {}
    for name, make in HANDMADE.items():
        description = make()
        robots[name] = (description, spm_vib.load_robot(_handmade.write(description, root / name)))
    robots["gough_stewart"] = (_handmade.gough_stewart(), spm_vib.load_robot("gough_stewart"))
    return robots


@pytest.mark.parametrize("name", [*HANDMADE, "gough_stewart"])
def test_compliant_frequencies_equal_the_independent_pinocchio_model(handmade_robots, name):
    description, mechanism = handmade_robots[name]
    expected = _handmade.reference(description).frequencies_hz
    compliant = spm_vib.vibration_model(mechanism).compliant()
    assert compliant.n == expected.size
    np.testing.assert_allclose(compliant.modes().frequencies_hz, expected, rtol=TOLERANCE, atol=0)


@pytest.mark.parametrize("name", [*HANDMADE, "gough_stewart"])
def test_compliant_static_forces_equal_the_independent_pinocchio_model(handmade_robots, name):
    """Gravity and clearance: the same static strain energy F^T K^-1 F as the reference, and the
    platform sinks under gravity (the sign)."""
    description, mechanism = handmade_robots[name]
    ref = _handmade.reference(description)
    compliant = spm_vib.vibration_model(mechanism).compliant()
    for ours, theirs in ((compliant.gravity_force, ref.gravity_force), (compliant.clearance_force, ref.clearance_force)):
        energy = float(ours @ np.linalg.solve(compliant.K, ours))
        assert energy == pytest.approx(ref.static_energy(theirs), rel=TOLERANCE)
    sag = compliant.basis @ np.linalg.solve(compliant.K, compliant.gravity_force)
    assert sag[5] < 0.0  # along_z: gravity (0, 0, -9.81) pushes the platform down


def test_gough_stewart_overall_compliant_and_ideal_agree(handmade_robots):
    """Six-screw chains with actuation wrenches only: the three models are one (to 1e-9), and
    all equal the independent reference."""
    description, mechanism = handmade_robots["gough_stewart"]
    expected = _handmade.reference(description).frequencies_hz
    model = spm_vib.vibration_model(mechanism)
    for kind in ("overall", "ideal", "compliant"):
        np.testing.assert_allclose(model.structural(kind).modes().frequencies_hz, expected, rtol=TOLERANCE, atol=0, err_msg=kind)


def test_upu_overall_model_departs_from_the_compliant_one_and_check_warns(handmade_robots):
    """On the 3-UPU the paper's pseudo-inverse motion of a chain along a twist it cannot follow
    is not the compliant chain's: the overall model's frequencies differ from the reference by
    more than the warning threshold in at least one mode, and ``check`` warns (without failing)."""
    description, mechanism = handmade_robots["upu3"]
    expected = _handmade.reference(description).frequencies_hz
    gaps = compliant_gaps(spm_vib.vibration_model(mechanism))
    assert sorted(f for _, _, f in gaps) == pytest.approx(sorted(expected), rel=TOLERANCE)
    worst = max(abs(a - b) / b for _, a, b in gaps)
    assert worst > COMPLIANT_GAP_WARNING
    checks = run_checks(mechanism)
    warnings = [c for c in checks if not c.passed and c.warning]
    assert warnings and all("overall vs compliant" in c.name for c in warnings)
    assert not [c.line() for c in checks if c.failed]


def test_compliant_model_has_a_virtual_joint_per_constraint_wrench(handmade_robots):
    """The extended tree: one virtual joint per constraint wrench and per force actuation, named
    after its wrench, and the actuated joints it replaces locked."""
    from spm_vib.checks.pinocchio_reference import VIRTUAL_JOINT_PREFIX, compliant_tree, springs

    _, mechanism = handmade_robots["rps3"]
    model = spm_vib.vibration_model(mechanism)
    tree = compliant_tree(model.kinematics, springs(model.kinematics, model.stiffness, model.damping, model.clearance))
    virtual = sorted(n[len(VIRTUAL_JOINT_PREFIX) :] for n in tree.model.names if n.startswith(VIRTUAL_JOINT_PREFIX))
    assert virtual == sorted(model.wrench_names)
    assert len(tree.locked_v_indices) == 3
    assert tree.model.nv == mechanism.model.nv + len(model.wrench_names)


@pytest.mark.parametrize("name", [*HANDMADE, "gough_stewart"])
def test_compliant_matrices_in_platform_coordinates_equal_the_reference(handmade_robots, name):
    """With no internal freedom the compliant model's coordinates are the platform's ``q``:
    its M, K and C equal the reference's in those coordinates (``G = N (P N)^-1``, ``P`` the
    free-flyer's velocity map written in the test), 1e-9 relative; so its VRI (which depends on
    the coordinates) and its damping are pinned too."""
    description, mechanism = handmade_robots[name]
    M, K, C = _handmade.reference(description).in_platform_coordinates()
    compliant = spm_vib.vibration_model(mechanism).compliant()
    np.testing.assert_allclose(compliant.basis, np.eye(6), atol=0)
    for ours, theirs in ((compliant.M, M), (compliant.K, K), (compliant.C, C)):
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=TOLERANCE * np.abs(theirs).max())


@pytest.mark.parametrize("name", [*HANDMADE, "gough_stewart"])
def test_reciprocal_rows_give_the_compliant_stiffness(handmade_robots, name):
    """Each virtual joint is dual to its wrench, so the overall model with reciprocal-product
    rows (``rows="reciprocal"``, ``J = W o J_p``) has the compliant mechanism's stiffness: its K
    equals the joint-by-joint reference's K in platform coordinates (1e-9)."""
    description, mechanism = handmade_robots[name]
    _, K, _ = _handmade.reference(description).in_platform_coordinates()
    model = spm_vib.vibration_model(mechanism, rows="reciprocal")
    assert model.rows == "reciprocal"
    np.testing.assert_allclose(model.K, K, rtol=0, atol=TOLERANCE * np.abs(K).max())
