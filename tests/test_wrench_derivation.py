"""Wrench systems derived for the user (spm_vib.mechanism.wrench_derivation, ``spm-vib wrenches``).

References: the derived constraint system is reciprocal to the chain's twist system as Pinocchio
gives it (frame Jacobians of the closed tree, not the chain screws) and has rank 6 - d; the
hand-written wrenches of every bundled robot lie in it; the derived block pasted into the spec
(with the hand-written stiffnesses) gives the hand-written K to 1e-9 where both name the same
wrenches; a derived form stays a wrench of the system at another pose.
"""

from __future__ import annotations

import subprocess
import sys

import _delta
import numpy as np
import pytest
import scipy.linalg
import yaml
from _helpers import ROBOT_NAMES, read_robot, robot, write_robot_copy

import spm_vib
from spm_vib.checks.pinocchio_reference import ClosedLoopTree
from spm_vib.mechanism.wrench_derivation import derived_wrench_system, wrenches_yaml

TOLERANCE = 1e-9


def _pinocchio_chain_twists(mechanism, chain_index: int) -> np.ndarray:
    """Platform twists ([w; v_o], world) of the closed tree with only chain ``chain_index``
    closed: the null space of that chain's Pinocchio constraint Jacobian, its platform part."""
    tree = ClosedLoopTree(mechanism)
    q = mechanism.home.q
    jacobian = tree.constraint_jacobian(q)
    rows, start = [], 0
    for chain in mechanism.chains:
        for closure in chain.closures:
            size = 6 if closure.type == "weld" else 3 * (2 if closure.type == "revolute" else 1)
            if chain.index == chain_index:
                rows.append(jacobian[start : start + size])
            start += size
    columns = list(mechanism.chains[chain_index].v_indices)
    i = mechanism.model.idx_vs[mechanism.platform_joint_id]
    columns += list(range(i, i + 6))
    N = scipy.linalg.null_space(np.vstack(rows)[:, columns])
    free_flyer = N[-6:]  # LOCAL [v; w] of the platform joint
    data = mechanism.model.createData()
    import pinocchio as pin

    pin.forwardKinematics(mechanism.model, data, q)
    oMp = data.oMi[mechanism.platform_joint_id]
    twists = []
    for column in free_flyer.T:
        motion = oMp.act(pin.Motion(column[0:3], column[3:6]))  # world [v_o; w]
        twists.append(np.concatenate([motion.angular, motion.linear]))
    return np.array(twists).T


@pytest.fixture(scope="module")
def delta(tmp_path_factory):
    root = tmp_path_factory.mktemp("delta_wrenches")
    urdf, spec = _delta.urdf_and_spec(_delta.Delta())
    (root / spec["urdf"]).write_text(urdf)
    (root / "delta.yaml").write_text(yaml.safe_dump(spec))
    return spm_vib.load_robot(root / "delta.yaml")


@pytest.mark.parametrize("name", [*ROBOT_NAMES, "delta"])
def test_derived_constraint_system_is_reciprocal_and_complete(name, delta):
    mechanism = delta if name == "delta" else robot(name)
    derived = derived_wrench_system(mechanism)
    for chain_index, chain in enumerate(derived):
        twists = _pinocchio_chain_twists(mechanism, chain_index)
        rank = np.linalg.matrix_rank(twists, tol=1e-9)
        assert chain.twist_rank == rank and len(chain.constraint) == 6 - rank
        for wrench in chain.constraint:
            W = wrench.wrench
            power = W[0:3] @ twists[3:6] + W[3:6] @ twists[0:3]
            np.testing.assert_allclose(power, 0.0, atol=TOLERANCE)
        if chain.constraint:
            system = np.column_stack([w.wrench for w in chain.constraint])
            assert np.linalg.matrix_rank(system, tol=1e-9) == 6 - rank
        for wrench in chain.actuation:  # does work on the chain's motions, independent of the constraints
            W = wrench.wrench
            assert np.max(np.abs(W[0:3] @ twists[3:6] + W[3:6] @ twists[0:3])) > 1e-6


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_hand_written_constraint_wrenches_lie_in_the_derived_system(name):
    mechanism = robot(name)
    kinematics = spm_vib.mechanism_kinematics(mechanism, mechanism.home)
    derived = derived_wrench_system(mechanism)
    from spm_vib.mechanism.wrench_system import unit_wrench

    for wrench in mechanism.wrenches:
        if wrench.spec.kind != "constraint":
            continue
        chain = derived[wrench.chain]
        system = np.column_stack([w.wrench for w in chain.constraint])
        W = unit_wrench(kinematics, wrench)
        residual = W - system @ np.linalg.lstsq(system, W, rcond=None)[0]
        assert np.linalg.norm(residual) < TOLERANCE


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_pasted_block_gives_the_hand_written_stiffness(name, tmp_path):
    """The derived block, with each wrench's stiffness and damping taken from the hand-written
    wrench on the same line (|cos| = 1), replaces the spec's wrenches: same K to 1e-9 at home."""
    mechanism = robot(name)
    kinematics = spm_vib.mechanism_kinematics(mechanism, mechanism.home)
    from spm_vib.mechanism.wrench_system import unit_wrench

    written = {w.name: unit_wrench(kinematics, w) for w in mechanism.wrenches}
    block = yaml.safe_load(wrenches_yaml(derived_wrench_system(mechanism)))["wrenches"]
    urdf, spec = read_robot(name)
    by_name = {w["name"]: w for w in spec["wrenches"]}
    derived_units = [w.wrench for chain in derived_wrench_system(mechanism) for w in (*chain.actuation, *chain.constraint)]
    for entry, W in zip(block, derived_units):
        match = max(written, key=lambda n: abs(written[n] @ W) / np.linalg.norm(written[n]) / np.linalg.norm(W))
        cosine = abs(written[match] @ W) / np.linalg.norm(written[match]) / np.linalg.norm(W)
        assert cosine > 1 - 1e-12, f"{name}: derived wrench {entry['name']} is on no hand-written wrench's line"
        entry["stiffness"], entry["damping"] = by_name[match]["stiffness"], by_name[match]["damping"]
        entry["clearance"] = by_name[match].get("clearance", 0.0)
    spec["wrenches"] = block
    pasted = spm_vib.load_robot(write_robot_copy(tmp_path / name, name, spec, urdf))
    K_written = spm_vib.vibration_model(mechanism).K
    np.testing.assert_allclose(spm_vib.vibration_model(pasted).K, K_written, rtol=0, atol=TOLERANCE * np.abs(K_written).max())


def test_derived_forms_hold_away_from_home():
    """The Tricept's passive-leg wrenches, derived at home and checked near it, are still in the
    chain's constraint system at a pose 2 cm away (Pinocchio's twist system there)."""
    from spm_vib.description.spec import parse_spec
    from spm_vib.mechanism.wrench_system import check_wrench_reciprocity

    mechanism = robot("tricept")
    derived = derived_wrench_system(mechanism)
    urdf, spec = read_robot("tricept")
    spec["wrenches"] = [w for w in spec["wrenches"] if w["chain"] != "leg4"] + [
        {**w.entry, "stiffness": 1.0e7, "damping": 1.0e3} for w in derived[3].constraint
    ]
    other = spm_vib.Mechanism(parse_spec(spec, mechanism.spec.source), urdf, "tricept (derived)")
    far = spm_vib.assemble(other, {"tool_x": 0.02, "tool_y": -0.015, "tool_z": 1.22})
    assert far.residual < 1e-10
    check_wrench_reciprocity(spm_vib.mechanism_kinematics(other, far))  # raises if a derived form is not reciprocal there


@pytest.mark.slow
def test_cli_wrenches_prints_and_writes_the_block(tmp_path):
    out = tmp_path / "wrenches.yaml"
    result = subprocess.run(
        [sys.executable, "-m", "spm_vib.cli", "wrenches", "tricept", "--yaml", str(out)], capture_output=True, text=True, cwd=tmp_path, timeout=120
    )
    assert result.returncode == 0, result.stderr
    assert "chain leg4: twist system of rank 3; 3 constraint wrenches" in result.stdout
    block = yaml.safe_load(out.read_text())["wrenches"]
    assert len(block) == 6 and all(w["stiffness"] > 0 for w in block)
    assert "PLACEHOLDER" in out.read_text()
