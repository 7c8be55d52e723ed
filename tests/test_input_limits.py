"""The validation layer at the boundary, one rule at a time (issue 11): strict YAML, strict spec
keys, plausible numbers, the URDF pass, captured parser output, atomic outputs, bounded work.

Each expectation follows from the documented rule (docs/robot_format.md), not from a run.
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest
import yaml
from _helpers import read_robot, write_robot_copy

import spm_vib
from spm_vib.base.errors import (
    DescriptionError,
    FileFormatError,
    ImplausibleValueError,
    InvalidArgumentError,
    OutputPathError,
    UnknownKeyError,
    WorkloadError,
)
from spm_vib.description import spec as spec_module
from spm_vib.description.urdf_check import check_urdf, tree_extent
from spm_vib.description.yaml_loader import MAX_ALIASES, MAX_DEPTH, load_yaml_bytes
from spm_vib.display.outputs import OutputFiles

# --- strict YAML -------------------------------------------------------------------------------


def test_nesting_up_to_the_limit_is_read_and_beyond_it_refused():
    assert load_yaml_bytes(b"[" * MAX_DEPTH + b"1" + b"]" * MAX_DEPTH, "f.yaml") is not None
    with pytest.raises(FileFormatError, match="nested deeper than 50"):
        load_yaml_bytes(b"[" * (MAX_DEPTH + 1) + b"1" + b"]" * (MAX_DEPTH + 1), "f.yaml")
    with pytest.raises(FileFormatError, match="nested deeper"):  # far beyond Python's recursion limit
        load_yaml_bytes(b"[" * 100_000 + b"]" * 100_000, "f.yaml")


def test_duplicate_key_names_both_lines():
    with pytest.raises(UnknownKeyError) as info:
        load_yaml_bytes(b"a: 1\nb: 2\na: 3\n", "f.yaml")
    assert "f.yaml: a:" in str(info.value) and "lines 1 and 3" in str(info.value)


def test_aliases_are_counted_and_bombs_refused_before_expansion():
    few = b"x: &x [1, 2]\ny: [*x, *x]\n"
    assert load_yaml_bytes(few, "f.yaml") == {"x": [1, 2], "y": [[1, 2], [1, 2]]}
    many = b"x: &x 1\ny: [" + b", ".join([b"*x"] * (MAX_ALIASES + 1)) + b"]\n"
    with pytest.raises(FileFormatError, match="aliases"):
        load_yaml_bytes(many, "f.yaml")
    # 9 levels of 9 aliases: 72 aliases, but 9^9 = 387 million nodes once expanded
    lines = ["l0: &l0 [" + ", ".join(["lol"] * 9) + "]"]
    lines += [f"l{k}: &l{k} [" + ", ".join([f"*l{k - 1}"] * 9) + "]" for k in range(1, 9)]
    start = time.perf_counter()
    with pytest.raises(FileFormatError, match="alias bomb"):
        load_yaml_bytes("\n".join(lines).encode(), "bomb.yaml")
    assert time.perf_counter() - start < 5.0


def test_encoding_errors_name_file_and_offset():
    with pytest.raises(FileFormatError) as info:
        load_yaml_bytes(b"name: caf\xe9\n", "latin.yaml")
    assert "latin.yaml" in str(info.value) and "offset 9" in str(info.value) and "UTF-8" in str(info.value)
    assert load_yaml_bytes("\ufeffname: x\n".encode(), "bom.yaml") == {"name": "x"}  # a BOM is fine


def test_device_and_oversized_files_are_refused_unread(tmp_path):
    urdf_xml, spec = read_robot("tricept")
    spec_path = write_robot_copy(tmp_path, "tricept", {**spec, "urdf": "/dev/zero"}, urdf_xml)
    start = time.perf_counter()
    with pytest.raises(FileFormatError, match="not a regular file"):
        spm_vib.load_robot(spec_path)
    big = tmp_path / "big.yaml"
    with big.open("wb") as handle:
        handle.truncate(50_000_000)
    with pytest.raises(FileFormatError, match="50000000 bytes"):
        spm_vib.load_robot(big)
    assert time.perf_counter() - start < 5.0


# --- strict spec keys -----------------------------------------------------------------------


def _spec(name: str = "tricept") -> tuple[str, dict]:
    return read_robot(name)


def test_unknown_key_suggests_the_nearest_valid_one():
    urdf_xml, spec = _spec()
    spec["wrenches"][2].pop("clearance")
    spec["wrenches"][2]["clearence"] = 1e-3
    with pytest.raises(UnknownKeyError) as info:
        spm_vib.load_description(urdf_xml, spec, "t.yaml")
    assert "wrenches[2].clearence" in str(info.value) and "did you mean 'clearance'" in str(info.value)


def test_a_misspelt_required_key_is_named_in_the_missing_message():
    urdf_xml, spec = _spec()
    spec["wrenches"][0]["stifness"] = spec["wrenches"][0].pop("stiffness")
    with pytest.raises(DescriptionError, match=r"wrenches\[0\]\.stiffness: is missing \(the mapping has 'stifness'"):
        spm_vib.load_description(urdf_xml, spec, "t.yaml")


def test_the_typo_hint_prefers_a_key_no_mapping_reads():
    """Found by the campaign: ``joint`` misspelt ``ioint`` next to a valid ``point`` key; the
    hint must name the misspelling, not the valid key that happens to be as close."""
    urdf_xml, spec = _spec()
    spec["wrenches"][0]["ioint"] = spec["wrenches"][0].pop("joint")
    with pytest.raises(DescriptionError, match=r"wrenches\[0\]\.joint: is missing \(the mapping has 'ioint'"):
        spm_vib.load_description(urdf_xml, spec, "t.yaml")


def test_a_valid_key_the_mapping_does_not_use_is_refused():
    """``joint`` names the locked joint of an actuation wrench; a constraint wrench has none."""
    urdf_xml, spec = _spec()
    index = next(i for i, w in enumerate(spec["wrenches"]) if w["kind"] == "constraint")
    spec["wrenches"][index]["joint"] = "leg1_p"
    with pytest.raises(UnknownKeyError, match=rf"wrenches\[{index}\]\.joint: is not used"):
        spm_vib.load_description(urdf_xml, spec, "t.yaml")


def test_keys_read_for_the_bundled_robots_are_all_documented(monkeypatch):
    """Every key the parser reads (recorded while parsing each bundled spec) is in SPEC_KEYS, and
    the pending ``characteristic_length`` and torque ``point`` keys are there for the merge."""
    seen: dict[str, set] = {}
    original = spec_module._Fields.check_keys

    def record(fields):
        if fields.kind is not None:
            seen.setdefault(fields.kind, set()).update(k for k in fields.read if k in fields.data)
        return original(fields)

    monkeypatch.setattr(spec_module._Fields, "check_keys", record)
    for name in spm_vib.bundled_robot_names():
        spm_vib.load_robot(name)
    for kind, keys in seen.items():
        assert keys <= set(spec_module.SPEC_KEYS[kind]), (kind, keys - set(spec_module.SPEC_KEYS[kind]))
    assert "characteristic_length" in spec_module.SPEC_KEYS["top level"] and "point" in spec_module.SPEC_KEYS["wrench"]


def test_nul_in_urdf_field_names_the_field():
    urdf_xml, spec = _spec()
    with pytest.raises(DescriptionError, match=r"t.yaml: urdf: contains the control character U\+0000"):
        spm_vib.load_description(urdf_xml, {**spec, "urdf": "a\x00b.urdf"}, "t.yaml")


# --- plausible numbers ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "value", "fragment"),
    [
        ("stiffness", 1e300, "outside the sane range"),
        ("stiffness", 1e-300, "outside the sane range"),
        ("damping", 1e300, "exceeds the sane limit"),
        ("damping", 5e9, "damping / stiffness"),  # 5e9 N s/m on 5e7 N/m: a 100 s time constant
        ("clearance", 1e300, "is not small"),
        ("clearance", 0.5, "is not small"),  # half a metre of play on a 0.9 m robot
    ],
)
def test_implausible_wrench_numbers_name_file_and_field(field, value, fragment):
    urdf_xml, spec = _spec()
    spec["wrenches"][1][field] = value
    with pytest.raises(ImplausibleValueError) as info:
        spm_vib.load_description(urdf_xml, spec, "t.yaml")
    message = str(info.value)
    assert message.startswith(f"t.yaml: wrenches[1].{field}: ") and fragment in message
    assert "singular" not in message


# --- the URDF pass ------------------------------------------------------------------------------


def _urdf(links: str, joints: str = "") -> str:
    return f'<robot name="r"><link name="base"/>{links}{joints}</robot>'


def _inertial(ixx: float, iyy: float, izz: float, mass: str = "1") -> str:
    return f'<link name="b"><inertial><mass value="{mass}"/><inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/></inertial></link>'


_JOINT = '<joint name="j" type="fixed"><parent link="base"/><child link="b"/></joint>'


def test_triangle_inequality_boundary():
    check_urdf(_urdf(_inertial(1, 1, 2), _JOINT), "r.urdf")  # a thin flat plate: I1 + I2 = I3
    with pytest.raises(ImplausibleValueError, match="triangle inequality"):
        check_urdf(_urdf(_inertial(1, 1, 2.01), _JOINT), "r.urdf")
    with pytest.raises(ImplausibleValueError, match="positive definite"):
        check_urdf(_urdf(_inertial(-1, 1, 1), _JOINT), "r.urdf")


@pytest.mark.parametrize(("mass", "fragment"), [("nan", "finite"), ("inf", "finite"), ("-1", "> 0"), ("abc", "a number")])
def test_bad_masses(mass, fragment):
    with pytest.raises(ImplausibleValueError, match=fragment) as info:
        check_urdf(_urdf(_inertial(1, 1, 1, mass), _JOINT), "r.urdf")
    assert "link 'b' inertial mass" in str(info.value)


def test_tree_errors_are_named():
    second = '<joint name="k" type="fixed"><parent link="base"/><child link="b"/></joint>'
    with pytest.raises(FileFormatError, match="link 'b' has two parents"):
        check_urdf(_urdf('<link name="b"/>', _JOINT + second), "r.urdf")
    cycle = '<joint name="j1" type="fixed"><parent link="c"/><child link="b"/></joint><joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint>'
    with pytest.raises(FileFormatError, match="cycle"):
        check_urdf(_urdf('<link name="b"/><link name="c"/>', cycle), "r.urdf")
    with pytest.raises(FileFormatError, match="2 root links"):
        check_urdf(_urdf('<link name="b"/>'), "r.urdf")


def test_tree_extent_sums_joint_offsets_along_the_longest_path():
    joints = (
        '<joint name="j1" type="fixed"><parent link="base"/><child link="b"/><origin xyz="3 4 0"/></joint>'
        '<joint name="j2" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 2"/></joint>'
        '<joint name="j3" type="fixed"><parent link="base"/><child link="d"/><origin xyz="0 0 6"/></joint>'
    )
    assert tree_extent(check_urdf(_urdf('<link name="b"/><link name="c"/><link name="d"/>', joints), "r.urdf")) == pytest.approx(7.0)


def test_two_parents_is_an_error_not_a_crash(tmp_path):
    """The issue's SIGSEGV: an extra fixed joint back up the chain, through load_robot."""
    urdf_xml, spec = read_robot("gough_stewart")
    urdf_xml = urdf_xml.replace("</robot>", '<joint name="back" type="fixed"><parent link="platform"/><child link="leg1_lower"/></joint></robot>')
    spec_path = write_robot_copy(tmp_path, "gough_stewart", spec, urdf_xml)
    with pytest.raises(FileFormatError, match="'leg1_lower' has two parents"):
        spm_vib.load_robot(spec_path)


def test_parser_output_is_folded_into_the_message(capfd):
    urdf_xml, spec = read_robot("tricept")
    bad = urdf_xml.replace('type="revolute"', 'type="bogus"', 1)
    with pytest.raises(DescriptionError) as info:
        spm_vib.load_description(bad, spec, "t.yaml")
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""  # nothing reached the terminal
    assert "bogus" in str(info.value) and len(str(info.value)) < 500
    assert not re.search(r"at line \d+ in /", str(info.value))  # the parser's source locations dropped


# --- results finite, atomic outputs, bounded work ---------------------------------------------


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the overflow itself
def test_gravity_overflow_is_named():
    """A gravity whose static force would overflow is refused before any model is built."""
    robot = spm_vib.load_robot("tricept")
    with pytest.raises(InvalidArgumentError, match=r"gravity of 1e\+308 m/s\^2 is implausible"):
        spm_vib.vibration_model(robot, gravity=[0.0, 0.0, 1e308])


def test_outputs_are_all_or_nothing(tmp_path):
    with OutputFiles() as outputs:
        a = outputs.request("--a", tmp_path / "a.txt")
        b = outputs.request("--b", tmp_path / "b.txt")
        outputs.stage(a).write_text("A")
        outputs.stage(b).write_text("B")
        # leaving without commit: nothing is left behind
    assert sorted(p.name for p in tmp_path.iterdir()) == []
    with OutputFiles() as outputs:
        a = outputs.request("--a", tmp_path / "a.txt")
        outputs.stage(a).write_text("A")
        assert outputs.commit() == [a]
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"] and a.read_text() == "A"
    with pytest.raises(OutputPathError, match="--c .*does not exist"):
        OutputFiles().request("--c", tmp_path / "missing" / "c.txt")
    with pytest.raises(OutputPathError, match="is a directory"):
        OutputFiles().request("--d", tmp_path)
    twice = OutputFiles()
    twice.request("--e", tmp_path / "e.png")
    with pytest.raises(OutputPathError, match="the same file as --e"):
        twice.request("--f", tmp_path / "." / "e.png")


def test_map_of_failed_poses_is_an_error(tmp_path, capsys):
    """Every pose of a 2 x 2 grid (the corners of a 1.2 m square around home) beyond the legs'
    reach: exit 2, no 'nan at no pose', no file."""
    from spm_vib.cli.app import main

    urdf_xml, spec = read_robot("gough_stewart")
    spec["workspace"]["x"] = spec["workspace"]["y"] = [-0.6, 0.6]
    spec_path = write_robot_copy(tmp_path, "gough_stewart", spec, urdf_xml)
    status = main(["map", str(spec_path), "--grid", "2", "--out", str(tmp_path / "m.npz")])
    captured = capsys.readouterr()
    assert status == 2 and captured.out == ""
    assert "none of the 4 poses" in captured.err and "nan" not in captured.err.lower()
    assert not (tmp_path / "m.npz").exists()


def test_grid_estimate_refuses_long_work_unless_allowed(monkeypatch):
    from spm_vib.sweeps import workload

    robot = spm_vib.load_robot("gough_stewart")
    clock = iter(np.arange(0.0, 1e6, 1.0))  # every reading one second later: about 3.9 ms per probe pose
    monkeypatch.setattr(workload.time, "perf_counter", lambda: float(next(clock)))
    with pytest.raises(WorkloadError) as info:
        workload.plan_grid_sweep(robot, 400)
    assert "160000 poses" in str(info.value) and "--allow-long" in str(info.value) and "min" in str(info.value)
    plan = workload.plan_grid_sweep(robot, 400, allow_long=True)
    assert plan.n_poses == 160_000 and plan.show_progress
    with pytest.raises(WorkloadError, match="at most 1000000 poses"):
        workload.plan_grid_sweep(robot, 10_000, allow_long=True)
    monkeypatch.setattr(workload, "usable_cores", lambda: 2)  # two workers share the poses; a third waits for a core
    for workers in (2, 3):
        shared = workload.plan_grid_sweep(robot, 400, allow_long=True, workers=workers)
        assert shared.estimated_seconds == pytest.approx(shared.n_poses * shared.seconds_per_pose / 2, rel=1e-12)
    with pytest.raises(WorkloadError, match="min on 2 workers"):
        workload.plan_grid_sweep(robot, 400, workers=2)


def test_yaml_dump_of_bundled_spec_round_trips_strictly():
    """The bundled specs pass the strict loader unchanged (no duplicate keys, no unknown ones)."""
    for name in spm_vib.bundled_robot_names():
        from spm_vib.description.catalog import robot_spec_path

        path = robot_spec_path(name)
        assert load_yaml_bytes(path.read_bytes(), str(path)) == yaml.safe_load(path.read_text())


def test_vri_initial_conditions_and_offset_switches_are_checked():
    """c1, c2 beyond 1e6 (whose squares in Eq. 51 would overflow at 1e154) and offset switches
    that are not booleans are refused with one error naming the argument."""
    from spm_vib.sweeps.sweep import sweep_poses, workspace_grid
    from spm_vib.vibration.vri import MAX_INITIAL_CONDITION, VriOptions

    mechanism = spm_vib.load_robot("tricept")
    with pytest.raises(InvalidArgumentError, match=r"c1 \(initial displacement size\) must be <= 1e\+06"):
        spm_vib.vibration_model(mechanism).vri(c1=1e160)
    with pytest.raises(InvalidArgumentError, match="c2"):
        sweep_poses(mechanism, workspace_grid(mechanism, 2)[0], progress=False, c2=1e308)
    for bad in ("no", float("nan"), 1, None):
        with pytest.raises(InvalidArgumentError, match="gravity must be True or False"):
            sweep_poses(mechanism, workspace_grid(mechanism, 2)[0], progress=False, gravity=bad)
        with pytest.raises(InvalidArgumentError, match="clearance must be True or False"):
            VriOptions(clearance=bad)
    assert VriOptions(c1=MAX_INITIAL_CONDITION, gravity=np.bool_(False)).gravity is False


@pytest.mark.parametrize("scale", [1e-200, 1e-5, 1e5, 1e300])
def test_a_fixed_direction_vector_of_any_scale_gives_the_same_robot(tmp_path, scale):
    """A ``vector`` direction has no scale: huge entries (whose squares overflow) and tiny ones
    give the unit wrenches, hence the frequencies, of the vector scaled to unit length, to 1e-13."""
    urdf, spec = read_robot("rrr3_planar")
    spec = yaml.safe_load(yaml.safe_dump(spec))
    scaled = 0
    for wrench in spec["wrenches"]:
        if "vector" in wrench.get("direction", {}):
            wrench["direction"]["vector"] = [v * scale for v in wrench["direction"]["vector"]]
            scaled += 1
    assert scaled
    reference = spm_vib.vibration_model(spm_vib.load_robot("rrr3_planar")).modes().frequencies_hz
    mechanism = spm_vib.load_robot(write_robot_copy(tmp_path / "scaled", "rrr3_planar", spec, urdf))
    np.testing.assert_allclose(spm_vib.vibration_model(mechanism).modes().frequencies_hz, reference, rtol=1e-13)


def test_a_direction_without_length_names_the_wrench_and_the_pose(tmp_path):
    """A force along two frames' origins that coincide (the planar 3-RRR's third joint and its
    tip at home) has no direction there: one DescriptionError naming the file, the wrench field
    and the pose."""
    urdf, spec = read_robot("rrr3_planar")
    spec = yaml.safe_load(yaml.safe_dump(spec))
    index = next(k for k, w in enumerate(spec["wrenches"]) if w["type"] == "force" and w["kind"] == "constraint")
    spec["wrenches"][index]["direction"] = {"from": "leg1_r3", "to": "leg1_tip"}
    path = write_robot_copy(tmp_path / "coincident", "rrr3_planar", spec, urdf)
    with pytest.raises(DescriptionError, match=rf"wrenches\[{index}\]\.direction: .* has no direction \(zero-length vector\) at Pose\(x=0, y=0, z=0\.05"):
        spm_vib.load_robot(path)
