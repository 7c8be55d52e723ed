"""The bundled robots of issue 9 against Pinocchio models built independently, joint by joint.

Robots: ``upu3`` (Tsai's translational 3-UPU, one constraint couple per leg), ``rrr3_planar``
(planar 3-RRR with all nine constraint wrenches), ``rrr3_spherical`` (Agile-Eye-like spherical
3-RRR with all nine constraint forces) and ``ups8`` (redundantly actuated 8-UPS).

Reference (tests/_handmade.py): each robot's geometry, masses and wrenches read as data from
``benchmark_parameters.yaml`` and assembled with ``pin.Model.addJoint``, every constraint
wrench a virtual joint, every locked actuator replaced by its spring, closed by Pinocchio's
constraint models and linearised on the closure null space. ``rigid_constraints=True`` leaves
the constraint virtual joints out: the real chains, the ideal mechanism.

Tolerances: frequencies 1e-9 relative (measured: below 1e-13); a singular wrench set is one
whose reference stiffness has an eigenvalue below 1e-12 of its largest (measured: below 1e-16,
the regular ones above 8e-3).
"""

from __future__ import annotations

import functools
import itertools

import _handmade
import numpy as np
import pytest
import yaml
from _helpers import (
    MORE_ROBOT_NAMES,
    assembled_poses,
    read_robot,
    robot,
    write_robot_copy,
)

import spm_vib
from spm_vib.base.errors import SpmVibError
from spm_vib.checks.cross_checks import run_checks
from spm_vib.mechanism.kinematics import mechanism_kinematics
from spm_vib.mechanism.wrench_system import check_wrench_reciprocity, unit_wrenches

TOLERANCE = 1e-9
SINGULAR = 1e-12
DESCRIPTIONS = {
    "upu3": _handmade.upu3_bundled,
    "rrr3_planar": _handmade.rrr3_planar,
    "rrr3_spherical": _handmade.rrr3_spherical,
    "ups8": _handmade.ups8,
}
#: (actuation, constraint) wrenches and degrees of freedom, as the issue asks for each robot.
WRENCH_COUNTS = {"upu3": (3, 3), "rrr3_planar": (3, 9), "rrr3_spherical": (3, 9), "ups8": (8, 0)}
DOF = {"upu3": 3, "rrr3_planar": 3, "rrr3_spherical": 3, "ups8": 6}
#: Robots whose overall model departs from the compliant one by more than the warning threshold
#: of ``spm-vib check`` in some mode (the 3-UPU: the paper's pseudo-inverse motion of a leg along
#: a twist it cannot follow); the others warn of nothing.
GAP_WARNED = {"upu3"}


@functools.cache
def _reference(name: str, rigid_constraints: bool = False) -> _handmade.Reference:
    return _handmade.reference(DESCRIPTIONS[name](), rigid_constraints=rigid_constraints)


@functools.cache
def _model(name: str) -> spm_vib.VibrationModel:
    return spm_vib.vibration_model(robot(name))


def test_every_new_robot_is_bundled():
    assert set(MORE_ROBOT_NAMES) == set(DESCRIPTIONS)
    assert set(MORE_ROBOT_NAMES) <= set(spm_vib.bundled_robot_names())


@pytest.mark.parametrize("name", MORE_ROBOT_NAMES)
def test_loads_by_name_with_its_wrench_system(name):
    """Wrench counts and DOF as designed; the wrenches span all six directions at home (SVD
    of the unit wrenches) and every actuated joint has its actuation wrench."""
    mechanism = spm_vib.load_robot(name)
    kinds = [w.spec.kind for w in mechanism.wrenches]
    assert (kinds.count("actuation"), kinds.count("constraint")) == WRENCH_COUNTS[name]
    assert mechanism.spec.dof == DOF[name]
    s = np.linalg.svd(unit_wrenches(mechanism_kinematics(mechanism, mechanism.home)), compute_uv=False)
    assert s.size == 6 and s[-1] > 1e-3 * s[0]
    locked = {(w.spec.chain, w.spec.joint) for w in mechanism.wrenches if w.spec.kind == "actuation"}
    assert locked == {(c.name, j) for c in mechanism.spec.chains for j in c.actuated}


@pytest.mark.slow
@pytest.mark.parametrize("name", MORE_ROBOT_NAMES)
def test_compliant_frequencies_equal_the_independent_pinocchio_model(name):
    expected = _reference(name).frequencies_hz
    compliant = _model(name).compliant()
    assert compliant.n == expected.size
    np.testing.assert_allclose(compliant.modes().frequencies_hz, expected, rtol=TOLERANCE, atol=0)


@pytest.mark.slow
@pytest.mark.parametrize("name", MORE_ROBOT_NAMES)
def test_ideal_frequencies_equal_the_reference_with_rigid_constraints(name):
    expected = _reference(name, rigid_constraints=True).frequencies_hz
    ideal = _model(name).ideal()
    assert ideal.n == DOF[name] == expected.size
    np.testing.assert_allclose(ideal.modes().frequencies_hz, expected, rtol=TOLERANCE, atol=0)


@pytest.mark.parametrize(("name", "scale"), [("upu3", 1e8), ("rrr3_planar", 1e4), ("rrr3_spherical", 1e4)])
def test_rigid_reference_is_the_stiff_constraint_limit(name, scale):
    """The reference itself: its rigid variant is the limit of constraint springs made ``scale``
    times stiffer (lowest DOF frequencies to 1e-6; the rest go to infinity). The 3-UPU's
    constraint couples couple with its translations, the error falls as 1/scale (measured
    2.5e-7 at 1e8); the 3-RRRs' in-plane or rotational modes do not load their constraint
    springs (measured 1e-10 and 7e-10 at 1e4, round-off that grows with the scale)."""
    description = DESCRIPTIONS[name]()
    for leg in description.legs:
        for wrench in leg.wrenches:
            if wrench.spec["kind"] == "constraint":
                wrench.spec = {**wrench.spec, "stiffness": wrench.spec["stiffness"] * scale}
    stiff = _handmade.reference(description).frequencies_hz
    rigid = _reference(name, rigid_constraints=True).frequencies_hz
    np.testing.assert_allclose(stiff[: rigid.size], rigid, rtol=1e-6, atol=0)
    assert stiff[rigid.size] > 100 * rigid[-1]


@pytest.mark.parametrize("name", MORE_ROBOT_NAMES)
def test_every_wrench_is_reciprocal_to_its_chain_across_the_workspace(name):
    for case in assembled_poses(name):
        check_wrench_reciprocity(case.kin)


@pytest.mark.slow
@pytest.mark.parametrize("name", MORE_ROBOT_NAMES)
def test_check_has_no_failure(name):
    checks = run_checks(robot(name))
    assert not [c.line() for c in checks if c.failed]
    warned = [c for c in checks if not c.passed and c.warning]
    assert all("overall vs compliant" in c.name for c in warned)
    assert bool(warned) == (name in GAP_WARNED)


def test_redundant_hexapod_overall_equals_compliant_and_the_reference():
    """Six-screw chains with actuation wrenches only: the overall, ideal and compliant models
    are one, and equal the independent reference, with all eight legs' stiffness."""
    expected = _reference("ups8").frequencies_hz
    model = _model("ups8")
    for kind in ("overall", "ideal", "compliant"):
        np.testing.assert_allclose(model.structural(kind).modes().frequencies_hz, expected, rtol=TOLERANCE, atol=0, err_msg=kind)


def _six_of_eight(tmp_path, passive: tuple[int, int]) -> spm_vib.Mechanism:
    """The bundled 8-UPS with only six actuators listed: legs ``passive`` (1-based) keep their
    joints and masses, their prismatic joints are free and have no wrench."""
    urdf, spec = read_robot("ups8")
    spec = yaml.safe_load(yaml.safe_dump(spec))
    passive_chains = {f"leg{i}" for i in passive}
    for chain in spec["chains"]:
        if chain["name"] in passive_chains:
            chain["actuated"] = []
    spec["wrenches"] = [w for w in spec["wrenches"] if w["chain"] not in passive_chains]
    return spm_vib.load_robot(write_robot_copy(tmp_path / f"passive_{passive[0]}{passive[1]}", "ups8", spec, urdf))


@pytest.mark.slow
def test_six_of_eight_actuators_is_a_different_robot(tmp_path):
    """Every choice of six actuators out of eight: either the six wrenches are singular (spm_vib
    refuses the model, and the reference stiffness has a null direction too), or the robot's
    frequencies equal the reference with those two legs passive, and its first frequency is
    more than 10 % below the redundant robot's."""
    first = _model("ups8").modes().frequencies_hz[0]
    singular, regular = [], []
    for passive in itertools.combinations(range(1, 9), 2):
        reference = _handmade.reference(_handmade.ups8(passive))
        eigenvalues = np.linalg.eigvalsh(reference.K)
        mechanism = _six_of_eight(tmp_path, passive)
        if eigenvalues[0] < SINGULAR * eigenvalues[-1]:
            with pytest.raises(SpmVibError, match="without stiffness"):
                spm_vib.vibration_model(mechanism)
            singular.append(passive)
            continue
        frequencies = spm_vib.vibration_model(mechanism).modes().frequencies_hz
        np.testing.assert_allclose(frequencies, reference.frequencies_hz, rtol=TOLERANCE, atol=0, err_msg=str(passive))
        assert frequencies[0] < 0.9 * first, passive
        regular.append(passive)
    assert singular and regular  # both kinds occur in this layout


@pytest.mark.slow
@pytest.mark.parametrize("name", [*MORE_ROBOT_NAMES, "delta"])
def test_new_robots_go_through_sweeps_and_the_viewer(name, tmp_path):
    """Each new bundled robot sweeps a 2 x 2 workspace grid with every pose ok and each pose's
    first frequency equal to a direct vibration_model call (1e-9), and its mode-shape page
    is written with the frequency of the model it animates."""
    from spm_vib.display import viewer

    mechanism = spm_vib.load_robot(name)
    targets, _ = spm_vib.workspace_grid(mechanism, 2)
    result = spm_vib.sweep_poses(mechanism, targets, progress=False)
    assert np.all(result.ok), result.reasons
    direct = [spm_vib.vibration_model(mechanism, t).modes().frequencies_hz[0] for t in targets]
    np.testing.assert_allclose(result.first_frequency_hz, direct, rtol=1e-9)
    model = spm_vib.vibration_model(mechanism)
    animation = viewer.write_static_html(tmp_path / f"{name}.html", model, mode=1, model_kind="compliant")
    assert (tmp_path / f"{name}.html").stat().st_size > 10_000
    assert animation.frequency_hz == pytest.approx(model.compliant().modes().frequencies_hz[0], rel=1e-12)
