"""Loops inside chains: a Delta robot whose parallelograms are real loops (tests/_delta.py).

References (independent of spm_vib): the ideal model against a closed-form lumped-mass Delta
(massless rods, point masses at the elbows) to 1e-9; the compliant model against the Delta
built joint by joint in Pinocchio with point anchors at the platform, to 1e-9; the same Delta
described with an internal closure (each parallelogram closed on a distal bar that is welded to
the platform) gives the same frequencies to 1e-9. Errors: a closure frame that does not exist,
a parallelogram that cannot be assembled, a closure to another chain.
"""

from __future__ import annotations

import dataclasses

import _delta
import numpy as np
import pytest
import yaml

import spm_vib
from spm_vib.base.errors import DescriptionError, UnreachablePoseError

TOLERANCE = 1e-9


def _load(tmp_path, urdf: str, spec: dict, name: str = "delta") -> spm_vib.Mechanism:
    folder = tmp_path / name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / spec["urdf"]).write_text(urdf)
    (folder / f"{name}.yaml").write_text(yaml.safe_dump(spec, sort_keys=False))
    return spm_vib.load_robot(folder / f"{name}.yaml")


def test_delta_ideal_model_equals_the_lumped_mass_closed_form(tmp_path):
    delta = _delta.Delta()
    model = spm_vib.vibration_model(_load(tmp_path, *_delta.urdf_and_spec(delta)))
    np.testing.assert_allclose(model.ideal().modes().frequencies_hz, _delta.lumped_ideal_frequencies(delta), rtol=TOLERANCE, atol=0)


@pytest.mark.parametrize("rod_mass", [0.0, 0.08])
def test_delta_compliant_model_equals_the_joint_by_joint_pinocchio_model(tmp_path, rod_mass):
    delta = dataclasses.replace(_delta.Delta(), rod_mass=rod_mass)
    model = spm_vib.vibration_model(_load(tmp_path, *_delta.urdf_and_spec(delta)))
    np.testing.assert_allclose(model.compliant().modes().frequencies_hz, _delta.compliant_reference_frequencies(delta), rtol=TOLERANCE, atol=0)


def test_delta_chains_have_the_twist_system_of_a_parallelogram_leg(tmp_path):
    """Each leg follows 3 translations and 2 rotations (about a and a x b), not the rotation about
    b: its twist system has rank 5 and annihilates the couple along b (from the geometry)."""
    delta = _delta.Delta()
    mechanism = _load(tmp_path, *_delta.urdf_and_spec(delta))
    kinematics = spm_vib.mechanism_kinematics(mechanism, mechanism.home)
    legs, _ = delta.legs()
    for chain, (a, _, _, _, r) in zip(kinematics.chains, legs):
        b = np.cross(a, r) / np.linalg.norm(np.cross(a, r))
        assert chain.twist_system.shape[1] == 5
        np.testing.assert_allclose(b @ chain.twist_system[0:3], 0.0, atol=1e-12)  # a couple along b does no work
        assert np.linalg.norm(np.cross(a, b) @ chain.twist_system[0:3]) > 0.1


def _with_distal_bar(delta: _delta.Delta) -> tuple[str, dict]:
    """The same Delta with each parallelogram closed inside its chain: rod a carries a massless
    distal bar on a spherical joint (three revolutes), rod b closes on that bar (an internal point
    closure, ``link_frame``), and the bar is welded to the platform."""
    urdf, spec = _delta.urdf_and_spec(delta)
    legs, origin = delta.legs()
    extra = []
    half = delta.bar_width / 2
    for i, (a, _, _elbow, P, _) in enumerate(legs):
        n = f"leg{i + 1}"
        Pa, Pb = P + half * a, P - half * a
        parent = f"{n}_a_s"
        for k, axis in enumerate(np.eye(3)):
            child = f"{n}_bar_{k}" if k < 2 else f"{n}_bar"
            extra.append(f'<link name="{child}"/>')
            extra.append(
                f'<joint name="{n}_bar_s{k}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 0" rpy="0 0 0"/>'
                f'<axis xyz="{" ".join(map(str, axis))}"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
            )
            parent = child
        extra.append(
            f'<link name="{n}_bar_b"/><joint name="{n}_bar_b_fixed" type="fixed"><parent link="{n}_bar"/><child link="{n}_bar_b"/>'
            f'<origin xyz="{" ".join(map(repr, (Pb - Pa).tolist()))}" rpy="0 0 0"/></joint>'
        )
        extra.append(
            f'<link name="{n}_bar_o"/><joint name="{n}_bar_o_fixed" type="fixed"><parent link="{n}_bar"/><child link="{n}_bar_o"/>'
            f'<origin xyz="{" ".join(map(repr, (P - Pa).tolist()))}" rpy="0 0 0"/></joint>'
        )
        extra.append(
            f'<link name="platform_{n}_o"/><joint name="platform_{n}_o_fixed" type="fixed"><parent link="platform"/><child link="platform_{n}_o"/>'
            f'<origin xyz="{" ".join(map(repr, (P - origin).tolist()))}" rpy="0 0 0"/></joint>'
        )
        chain = spec["chains"][i]
        chain["joints"] = chain["joints"][:3] + [f"{n}_bar_s{k}" for k in range(3)] + chain["joints"][3:]
        chain["closures"] = [
            {"type": "weld", "chain_frame": f"{n}_bar_o", "platform_frame": f"platform_{n}_o"},
            {"type": "point", "chain_frame": f"{n}_b_s", "link_frame": f"{n}_bar_b"},
        ]
    return urdf.replace("</robot>", "\n".join(extra) + "\n</robot>"), spec


@pytest.mark.parametrize("rod_mass", [0.0, 0.08])
def test_an_internal_closure_describes_the_same_delta(tmp_path, rod_mass):
    delta = dataclasses.replace(_delta.Delta(), rod_mass=rod_mass)
    model = spm_vib.vibration_model(_load(tmp_path, *_with_distal_bar(delta), name="delta_bar"))
    np.testing.assert_allclose(model.compliant().modes().frequencies_hz, _delta.compliant_reference_frequencies(delta), rtol=TOLERANCE, atol=0)
    if rod_mass == 0.0:
        np.testing.assert_allclose(model.ideal().modes().frequencies_hz, _delta.lumped_ideal_frequencies(delta), rtol=TOLERANCE, atol=0)


def test_a_closure_frame_that_does_not_exist(tmp_path):
    urdf, spec = _delta.urdf_and_spec(_delta.Delta())
    spec["chains"][1]["closures"][1]["platform_frame"] = "no_such_frame"
    with pytest.raises(DescriptionError) as caught:
        _load(tmp_path, urdf, spec)
    assert caught.value.field == "chains[1].closures[1].platform_frame" and "'no_such_frame'" in str(caught.value)


def test_a_closure_to_another_chain_names_both(tmp_path):
    urdf, spec = _delta.urdf_and_spec(_delta.Delta())
    spec["chains"][0]["closures"][1] = {"type": "point", "chain_frame": "leg1_b_s", "link_frame": "leg2_arm"}
    with pytest.raises(DescriptionError) as caught:
        _load(tmp_path, urdf, spec)
    assert caught.value.field == "chains[0].closures[1].link_frame"
    assert "'leg2'" in str(caught.value) and "one chain" in str(caught.value)


def test_a_parallelogram_that_cannot_be_assembled(tmp_path):
    """Rod b of leg 2 made 0.2 m longer than rod a, more than rod a and both bars together
    (0.55 + 2 x 0.06 m): the loop cannot close at any pose; the error names the chain. (A rod
    only slightly longer does close, with the platform tilted: the requested pose is then
    reported unreachable instead.)"""
    delta = _delta.Delta()
    urdf, spec = _delta.urdf_and_spec(delta)
    legs, _ = delta.legs()
    a, _, E, P, r = legs[1]
    old = " ".join(repr(float(v)) for v in (P - delta.bar_width / 2 * a) - (E - delta.bar_width / 2 * a))
    assert old in urdf
    urdf = urdf.replace(old, " ".join(repr(float(v)) for v in (P - E) + 0.2 * r), 1)
    with pytest.raises(UnreachablePoseError) as caught:
        _load(tmp_path, urdf, spec)
    assert "'leg2'" in str(caught.value) and "cannot be closed" in str(caught.value)


def _delta_from_parameters() -> _delta.Delta:
    """The bundled Delta's numbers, read from benchmark_parameters.yaml (data, not builder code)."""
    import math as _math

    p = yaml.safe_load(_delta.PARAMETERS.read_text())["delta"]
    return _delta.Delta(
        base_radius=p["base_radius"],
        arm=p["arm_length"],
        rod=p["rod_length"],
        platform_radius=p["platform_radius"],
        bar_width=p["bar_width"],
        arm_angle=_math.radians(p["arm_angle_deg"]),
        elbow_mass=p["arm"]["elbow_mass"],
        arm_inertia=p["arm"]["inertia_about_motor_axis"],
        rod_mass=p["rods"]["mass"],
        platform_mass=p["platform"]["mass"],
        motor_stiffness=p["wrenches_per_leg"]["actuation"]["stiffness"],
        couple_stiffness=p["wrenches_per_leg"]["constraint_couple"]["stiffness"],
    )


def test_bundled_delta_against_the_closed_form_and_the_joint_by_joint_model():
    delta = _delta_from_parameters()
    model = spm_vib.vibration_model(spm_vib.load_robot("delta"))
    np.testing.assert_allclose(model.ideal().modes().frequencies_hz, _delta.lumped_ideal_frequencies(delta), rtol=TOLERANCE, atol=0)
    np.testing.assert_allclose(model.compliant().modes().frequencies_hz, _delta.compliant_reference_frequencies(delta), rtol=TOLERANCE, atol=0)


@pytest.mark.slow
def test_bundled_delta_passes_every_applicable_check():
    from spm_vib.checks.cross_checks import run_checks

    checks = run_checks(spm_vib.load_robot("delta"))
    assert not [c.line() for c in checks if c.failed]
    not_applicable = [c for c in checks if not c.applicable]
    assert len(not_applicable) == 1 and "velocity terms" in not_applicable[0].note  # serial-only, said so
