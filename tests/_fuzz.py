"""Seeded generation of hostile inputs, their runs and the checks every run must pass.

Used by ``tests/test_fuzz.py`` (a few hundred cases, in CI) and ``benchmarks/fuzz_campaign.py``
(thousands, by hand). Every mutation starts from a bundled robot in ``robots/`` and is drawn
from a :class:`random.Random` seeded by the caller, so a failing case is reproduced by its seed
and index.

A CLI case is an ``spm-vib`` command line, the exit status it must end with, and the culprits
its error line must name (file, field, option); :func:`check_cli_result` checks a run of it. The
expectations come from the documented limits and from the mutation itself (the field that was
broken), never from a run of spm_vib.

CLI cases run in worker processes (:func:`run_cli_batches`): each worker imports spm_vib once
and calls ``spm_vib.cli.main(argv)`` per case with file descriptors 1 and 2 redirected to
files, which is the process's own path from ``argv`` to exit status (minus the interpreter's
start-up); a crash of the interpreter (e.g. SIGSEGV) fails the batch and names the case it was
in. :func:`run_cli_processes` runs cases as one process each, for a sample.
"""

from __future__ import annotations

import json
import os
import random
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from spm_vib.description import spec as spec_module

ROBOTS_ROOT = Path(__file__).resolve().parents[1] / "robots"
ROBOT_NAMES = ("a3_head", "gough_stewart", "rps2_ups2", "tricept")
#: Longest error line accepted (characters): a few hundred plus the temporary paths it names.
MAX_ERROR_CHARS = 600
_NONFINITE = re.compile(r"(?<![A-Za-z_])(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)

# Documented limits (docs/robot_format.md); the expectations below are derived from them.
MAX_DEPTH = 50
MAX_ALIASES = 200
MAX_EXPANDED_NODES = 200_000
MAX_SPEC_BYTES = 1_000_000
#: ``CliCase.status`` of a case that may succeed or fail.
ANY_STATUS = -1


@dataclass
class CliCase:
    """One command line and what its run must show.

    Attributes:
        kind: the class of hostile input (for counts).
        argv: the arguments after ``spm-vib``.
        status: the exit status required; ``ANY_STATUS``: 0 (finite output) or 2 (an error line
            naming one of the culprits), for random mutations that may leave a valid input.
        culprits: fragments the error line must contain (each inner tuple: any one of them).
        absent: paths that must not exist after the run (outputs of a failed command).
        produced: paths that must exist after a successful run.
    """

    kind: str
    argv: list[str]
    status: int = 2
    culprits: list[tuple[str, ...]] = field(default_factory=list)
    absent: list[str] = field(default_factory=list)
    produced: list[str] = field(default_factory=list)


# --- reading the bundled robots ----------------------------------------------------------------


def _robot_files(name: str) -> tuple[str, dict[str, Any], str]:
    """(URDF text, spec mapping, spec text) of a bundled robot."""
    spec_text = (ROBOTS_ROOT / name / f"{name}.yaml").read_text()
    spec = yaml.safe_load(spec_text)
    return (ROBOTS_ROOT / name / spec["urdf"]).read_text(), spec, spec_text


class _Workspace:
    """A directory of robot copies, one folder per case."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.count = 0

    def folder(self) -> Path:
        self.count += 1
        folder = self.root / f"case{self.count:05d}"
        folder.mkdir(parents=True)
        return folder

    def robot(self, name: str, spec_bytes: bytes | None = None, urdf_bytes: bytes | None = None, spec: dict | None = None) -> tuple[Path, Path]:
        """Write a robot copy (spec and URDF, each the bundled one unless given); return
        (spec path, URDF path)."""
        urdf_text, bundled_spec, spec_text = _robot_files(name)
        folder = self.folder()
        spec_path, urdf_path = folder / f"{name}.yaml", folder / bundled_spec["urdf"]
        if spec is not None:
            spec_bytes = yaml.safe_dump(spec, sort_keys=False).encode()
        spec_path.write_bytes(spec_bytes if spec_bytes is not None else spec_text.encode())
        urdf_path.write_bytes(urdf_bytes if urdf_bytes is not None else urdf_text.encode())
        return spec_path, urdf_path


# --- spec mutations ---------------------------------------------------------------------------

#: The keys each kind of spec mapping accepts: the parser's own list (tests/test_input_limits.py
#: checks that it holds every key the parser reads), so a misspelling is never a valid key.
_SPEC_FAMILIES = spec_module.SPEC_KEYS
_VALID_KEYS = {k for keys in _SPEC_FAMILIES.values() for k in keys}


def _typo(rng: random.Random, word: str) -> str:
    """A one-edit misspelling of ``word`` that is no valid key."""
    for _ in range(50):
        i = rng.randrange(len(word))
        edit = rng.choice(("drop", "double", "swap", "replace"))
        if edit == "drop" and len(word) > 3:
            candidate = word[:i] + word[i + 1 :]
        elif edit == "double":
            candidate = word[:i] + word[i] + word[i:]
        elif edit == "swap" and i < len(word) - 1:
            candidate = word[:i] + word[i + 1] + word[i] + word[i + 2 :]
        else:
            candidate = word[:i] + rng.choice("aeiouxz") + word[i + 1 :]
        if candidate != word and candidate not in _VALID_KEYS:
            return candidate
    return word + "_x"


def _case_encoding(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, spec, spec_text = _robot_files(name)
    choice = rng.choice(("latin1", "utf16", "random", "control"))
    culprit = ("UTF-8",)
    if choice == "latin1":
        data = spec_text.replace(f"description: {spec['description']}", f"description: caf\xe9 {spec['description']}", 1).encode("latin-1", "replace")
    elif choice == "utf16":
        data = spec_text.encode("utf-16")
    elif choice == "control":  # valid UTF-8, but a control character YAML does not allow
        data = spec_text.replace(
            f"description: {spec['description']}", f"description: {spec['description']}{chr(rng.choice((1, 5, 8, 17, 27, 127)))}", 1
        ).encode()
        culprit = ("YAML",)
    else:
        data = bytes(rng.randrange(256) for _ in range(rng.randrange(20, 400))) + b"\xff"
    spec_path, _ = ws.robot(name, spec_bytes=data)
    return CliCase(f"spec encoding ({choice})", ["modes", str(spec_path)], culprits=[(str(spec_path),), culprit])


def _case_nesting(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, spec, spec_text = _robot_files(name)
    depth = rng.choice((rng.randrange(2, MAX_DEPTH - 2), rng.randrange(MAX_DEPTH + 1, 5000)))
    style = rng.choice(("flow", "block"))
    if style == "flow":
        value = "[" * depth + "1" + "]" * depth
        text = spec_text.replace(f"description: {spec['description']}", f"description: {value}", 1)
    else:
        lines = "".join(" " * k + "d:\n" for k in range(depth - 1)) + " " * (depth - 1) + "d: 1\n"
        text = spec_text.replace(f"description: {spec['description']}\n", "description:\n" + "".join(" " + line for line in lines.splitlines(True)), 1)
    spec_path, _ = ws.robot(name, spec_bytes=text.encode())
    # too large: refused before parsing; nested deeper than the limit (counting the top-level
    # mapping that holds description): refused while parsing; else description is no string
    if len(text.encode()) > MAX_SPEC_BYTES:
        culprit = ("bytes",)
    elif depth + 1 > MAX_DEPTH:
        culprit = ("nested deeper",)
    else:
        culprit = ("description",)
    return CliCase(f"deep nesting ({style})", ["modes", str(spec_path)], culprits=[(str(spec_path),), culprit])


def _case_alias_bomb(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, spec, spec_text = _robot_files(name)
    while True:  # no draw within 5000 nodes of the limit: the rest of the spec adds a few hundred
        fan, levels = rng.randrange(2, 12), rng.randrange(2, 12)
        expanded = 1 + sum(_expanded_list(fan, level) for level in range(levels))
        if abs(expanded - MAX_EXPANDED_NODES) > 5000:
            break
    lines = [f"  - &a0 [{', '.join(['lol'] * fan)}]"]
    for level in range(1, levels):
        lines.append(f"  - &a{level} [{', '.join([f'*a{level - 1}'] * fan)}]")
    text = spec_text.replace(f"description: {spec['description']}\n", "description:\n" + "\n".join(lines) + "\n", 1)
    spec_path, _ = ws.robot(name, spec_bytes=text.encode())
    aliases = fan * (levels - 1)
    refused = aliases > MAX_ALIASES or expanded > MAX_EXPANDED_NODES
    culprit = ("alias",) if refused else ("description",)
    return CliCase("alias bomb", ["modes", str(spec_path)], culprits=[(str(spec_path),), culprit])


def _expanded_list(fan: int, level: int) -> int:
    """Nodes of the level-``level`` list of the bomb, expanded: a list of ``fan`` copies of the
    level below (level 0: ``fan`` scalars)."""
    return 1 + fan if level == 0 else 1 + fan * _expanded_list(fan, level - 1)


def _case_unknown_key(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, spec, _ = _robot_files(name)
    where = rng.choice(("top level", "wrench", "chain"))
    if where == "top level":
        mapping, path = spec, ""
    elif where == "wrench":
        i = rng.randrange(len(spec["wrenches"]))
        mapping, path = spec["wrenches"][i], f"wrenches[{i}]"
    else:
        i = rng.randrange(len(spec["chains"]))
        mapping, path = spec["chains"][i], f"chains[{i}]"
    how = rng.choice(("rename", "add typo", "add random"))
    if how == "rename":
        key = rng.choice([k for k in mapping if len(k) > 3])
        new = _typo(rng, key)
        mapping[new] = mapping.pop(key)
    elif how == "add typo":
        new = _typo(rng, rng.choice(_SPEC_FAMILIES[where]))
        mapping[new] = rng.choice((1e-3, "x", [1, 2], 0))
    else:
        new = "".join(rng.choice("abcdefghijklmnopqrstuvwxyz_") for _ in range(rng.randrange(3, 30)))
        while new in _VALID_KEYS:
            new += "q"
        mapping[new] = 1
    spec_path, _ = ws.robot(name, spec=spec)
    culprits = [(str(spec_path),), (new,)]
    if path:
        culprits.append((path,))
    return CliCase(f"unknown key ({how})", ["modes", str(spec_path)], culprits=culprits)


def _case_duplicate_key(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, _, spec_text = _robot_files(name)
    lines = spec_text.splitlines(True)
    candidates = [i for i, line in enumerate(lines) if re.match(r"^(  )?[a-z_]+: \S", line) and not line.lstrip().startswith("-")]
    i = rng.choice(candidates)
    key = lines[i].strip().split(":")[0]
    value = rng.choice((lines[i].split(":", 1)[1].strip(), "1", "other"))
    indent = lines[i][: len(lines[i]) - len(lines[i].lstrip())]
    lines.insert(i + 1, f"{indent}{key}: {value}\n")
    spec_path, _ = ws.robot(name, spec_bytes="".join(lines).encode())
    return CliCase("duplicate key", ["modes", str(spec_path)], culprits=[(str(spec_path),), (key,), ("twice",)])


_BAD_STIFFNESS = (float("nan"), float("inf"), -float("inf"), -1.0, 0.0, 1e300, 1e-300, 1e16, 1e-5, "abc", True, [1, 2], 10**400)
_BAD_DAMPING = (float("nan"), float("inf"), -1.0, 1e300, 1e16, "abc", False, {"a": 1})
_BAD_CLEARANCE = (float("nan"), float("inf"), -1e-3, 1e300, 1.0, "abc")


def _case_spec_number(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, spec, _ = _robot_files(name)
    i = rng.randrange(len(spec["wrenches"]))
    wrench = spec["wrenches"][i]
    what = rng.choice(("stiffness", "damping", "clearance", "damping ratio", "home", "tool"))
    if what == "stiffness":
        wrench["stiffness"] = rng.choice(_BAD_STIFFNESS)
        field_name = f"wrenches[{i}].stiffness"
    elif what == "damping":
        wrench["damping"] = rng.choice(_BAD_DAMPING)
        field_name = f"wrenches[{i}].damping"
    elif what == "damping ratio":  # finite and positive, but a time constant above 10 s
        wrench["damping"] = float(wrench["stiffness"]) * rng.uniform(11.0, 1e6)
        field_name = f"wrenches[{i}].damping"
    elif what == "clearance":
        if wrench["type"] == "joint":
            wrench["clearance"] = rng.choice((float("nan"), -1.0, 5.0))
        else:
            wrench["clearance"] = rng.choice(_BAD_CLEARANCE)
        field_name = f"wrenches[{i}].clearance"
    elif what == "home":
        spec["home_pose"]["position"][rng.randrange(3)] = rng.choice((float("nan"), float("inf"), "x"))
        field_name = "home_pose.position"
    else:
        spec["tool_point"] = [0.0, rng.choice((float("nan"), float("-inf"), None)), 0.0]
        field_name = "tool_point"
    spec_path, _ = ws.robot(name, spec=spec)
    return CliCase(f"spec number ({what})", ["modes", str(spec_path)], culprits=[(str(spec_path),), (field_name,)])


def _case_urdf_field(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, spec, _ = _robot_files(name)
    choice = rng.choice(("nul", "dev zero", "directory", "missing", "huge"))
    folder_hint = None
    if choice == "nul":
        spec["urdf"] = "a\x00b.urdf"
        culprit = ("urdf",)
    elif choice == "dev zero":
        spec["urdf"] = "/dev/zero"
        culprit = ("regular file",)
    elif choice == "directory":
        spec["urdf"] = "."
        culprit = ("regular file",)
    elif choice == "missing":
        spec["urdf"] = f"missing_{rng.randrange(10**6)}.urdf"
        culprit = (spec["urdf"],)
    else:
        folder_hint = "huge.urdf"
        spec["urdf"] = folder_hint
        culprit = ("bytes",)
    spec_path, _ = ws.robot(name, spec=spec)
    if folder_hint:
        with open(spec_path.parent / folder_hint, "wb") as handle:
            handle.truncate(10_000_001)  # sparse: one byte over the limit
    return CliCase(f"urdf field ({choice})", ["modes", str(spec_path)], culprits=[(str(spec_path),), ("urdf",), culprit])


def _case_spec_size(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    _, _, spec_text = _robot_files(name)
    data = spec_text.encode() + b"# " + b"x" * (1_000_000 + rng.randrange(1000)) + b"\n"
    spec_path, _ = ws.robot(name, spec_bytes=data)
    return CliCase("spec size", ["modes", str(spec_path)], culprits=[(str(spec_path),), ("bytes",)])


# --- URDF mutations ----------------------------------------------------------------------------


def _tree(name: str) -> tuple[ET.Element, dict[str, Any]]:
    urdf_text, spec, _ = _robot_files(name)
    return ET.fromstring(urdf_text), spec


def _write_tree(ws: _Workspace, name: str, root: ET.Element) -> tuple[Path, Path]:
    return ws.robot(name, urdf_bytes=ET.tostring(root, encoding="utf-8"))


def _case_urdf_mass(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    root, _ = _tree(name)
    link = rng.choice([link for link in root.findall("link") if link.find("inertial") is not None])
    value = rng.choice(("nan", "inf", "-inf", "-2", "1e300", "abc", "", "NaN", "1e999"))
    link.find("inertial/mass").set("value", value)
    spec_path, urdf_path = _write_tree(ws, name, root)
    return CliCase("urdf mass", ["modes", str(spec_path)], culprits=[(str(urdf_path),), (link.get("name"),), ("mass",)])


def _case_urdf_inertia(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    root, _ = _tree(name)
    link = rng.choice([link for link in root.findall("link") if link.find("inertial") is not None])
    inertia = link.find("inertial/inertia")
    how = rng.choice(("negative", "triangle", "nan", "coupled", "inf"))
    if how == "negative":
        inertia.set(rng.choice(("ixx", "iyy", "izz")), str(-rng.uniform(1e-3, 10)))
    elif how == "triangle":  # principal moments a, a, c with c > 2a
        a = rng.uniform(0.01, 1.0)
        inertia.attrib.update(ixx=str(a), iyy=str(a), izz=str(a * rng.uniform(2.1, 50)), ixy="0", ixz="0", iyz="0")
    elif how == "nan":
        inertia.set(rng.choice(("ixx", "ixy", "izz")), "nan")
    elif how == "coupled":  # |ixy| > sqrt(ixx iyy): not positive definite
        inertia.attrib.update(ixx="1", iyy="1", izz="1.5", ixy=str(rng.uniform(1.1, 5)), ixz="0", iyz="0")
    else:
        inertia.set("iyy", "inf")
    spec_path, urdf_path = _write_tree(ws, name, root)
    return CliCase(f"urdf inertia ({how})", ["modes", str(spec_path)], culprits=[(str(urdf_path),), (link.get("name"),), ("inertia",)])


def _case_urdf_origin(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    root, _ = _tree(name)
    joint = rng.choice([j for j in root.findall("joint") if j.find("origin") is not None])
    attribute = rng.choice(("xyz", "rpy"))
    joint.find("origin").set(attribute, rng.choice(("nan 0 0", "0 inf 0", "1 2", "0 0 1e999", "a b c", "0 0 0 0")))
    spec_path, urdf_path = _write_tree(ws, name, root)
    return CliCase(f"urdf origin {attribute}", ["modes", str(spec_path)], culprits=[(str(urdf_path),), (joint.get("name"),), ("origin",)])


def _case_urdf_tree(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    root, _ = _tree(name)
    joints = root.findall("joint")
    child_of = {j.find("child").get("link"): j for j in joints}
    children: dict[str, list[str]] = {}
    for j in joints:
        children.setdefault(j.find("parent").get("link"), []).append(j.find("child").get("link"))
    how = rng.choice(("two parents", "cycle", "unknown link", "self"))
    if how == "two parents":
        child = rng.choice(sorted(child_of))
        parent = rng.choice([link.get("name") for link in root.findall("link") if link.get("name") != child])
        extra = ET.SubElement(root, "joint", name=f"extra_{rng.randrange(1000)}", type=rng.choice(("fixed", "revolute")))
        ET.SubElement(extra, "parent", link=parent)
        ET.SubElement(extra, "child", link=child)
        if extra.get("type") == "revolute":
            ET.SubElement(extra, "axis", xyz="0 0 1")
            ET.SubElement(extra, "limit", lower="-1", upper="1", effort="1", velocity="1")
        culprits = [(child,), ("two parents",)]
    elif how == "cycle":
        with_descendants = [j for j in joints if children.get(j.find("child").get("link"))]
        joint = rng.choice(with_descendants)
        stack, descendants = [joint.find("child").get("link")], []
        while stack:
            for c in children.get(stack.pop(), []):
                descendants.append(c)
                stack.append(c)
        joint.find("parent").set("link", rng.choice(descendants))
        culprits = [("cycle",)]
    elif how == "unknown link":
        joint = rng.choice(joints)
        end = rng.choice(("parent", "child"))
        ghost = f"ghost_{rng.randrange(10**6)}"
        joint.find(end).set("link", ghost)
        culprits = [(ghost,)]
    else:
        joint = rng.choice(joints)
        joint.find("child").set("link", joint.find("parent").get("link"))
        culprits = [(joint.get("name"),)]
    spec_path, urdf_path = _write_tree(ws, name, root)
    return CliCase(f"urdf tree ({how})", ["modes", str(spec_path)], culprits=[(str(urdf_path),), *culprits])


def _case_urdf_text(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    urdf_text, _, _ = _robot_files(name)
    how = rng.choice(("truncated", "dtd", "nul", "latin1", "not a robot", "zero axis", "garbage"))
    data = urdf_text.encode()
    if how == "truncated":
        data = data[: int(len(data) * rng.uniform(0.05, 0.98))]
        culprit = ("XML",)
    elif how == "dtd":
        data = b'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY a "' + b"a" * rng.randrange(1, 100) + b'">]>\n' + data.split(b"\n", 1)[1]
        culprit = ("DTD",)
    elif how == "nul":
        k = rng.randrange(len(data))
        data = data[:k] + b"\x00" + data[k:]
        culprit = ("NUL",)
    elif how == "latin1":
        data = data.replace(b"<robot", b"<!-- r\xe9sum\xe9 --><robot", 1)
        culprit = ("UTF-8",)
    elif how == "not a robot":
        data = b"<model name='x'><link name='a'/></model>"
        culprit = ("<robot>",)
    elif how == "zero axis":
        data = re.sub(rb'<axis xyz="[^"]*"', b'<axis xyz="0 0 0"', data, count=1)
        culprit = ("axis",)
    else:
        data = bytes(rng.randrange(32, 127) for _ in range(rng.randrange(1, 500)))
        culprit = ("XML", "<robot>")
    spec_path, urdf_path = ws.robot(name, urdf_bytes=data)
    return CliCase(f"urdf text ({how})", ["modes", str(spec_path)], culprits=[(str(urdf_path),), culprit])


# --- command-line numbers and output paths ------------------------------------------------------


def _case_cli_number(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    huge = rng.choice(("1e300", "1e308", "-1e308", "inf", "-inf", "nan", "1e13", "1e400"))
    how = rng.choice(("frequency", "free", "force", "duration", "samples", "amplitude", "pose", "mode", "grid"))
    if how == "frequency":
        value = rng.choice((huge, "-1", "2e9"))
        return CliCase("cli number --frequency", ["response", name, "--force", "0,0,0,0,0,1", "--frequency", value], culprits=[("--frequency",)])
    if how in ("free", "force"):
        values = ["0"] * 6
        values[rng.randrange(6)] = huge
        extra = ["--frequency", "10"] if how == "force" else []
        return CliCase(f"cli number --{how}", ["response", name, f"--{how}", ",".join(values), *extra], culprits=[(f"--{how}",)])
    if how == "duration":
        return CliCase(
            "cli number --duration", ["response", name, "--free", "0,0,0,0,0,0", "--duration", rng.choice((huge, "0", "-1", "2e6"))], culprits=[("--duration",)]
        )
    if how == "samples":
        return CliCase(
            "cli number --samples",
            ["response", name, "--free", "0,0,0,0,0,0", "--samples", rng.choice(("0", "1", "-5", "1000000000", str(10**30)))],
            culprits=[("--samples",)],
        )
    if how == "amplitude":
        html = ws.folder() / "x.html"
        return CliCase(
            "cli number --amplitude",
            ["show", name, "--html", str(html), "--amplitude", rng.choice((huge, "-1", "0", "1e3"))],
            culprits=[("--amplitude",)],
            absent=[str(html)],
        )
    if how == "pose":
        coordinate = rng.choice(_independent(name))
        return CliCase("cli number --pose", ["modes", name, "--pose", f"{coordinate}={huge}"], culprits=[(coordinate,)])
    if how == "mode":
        html = ws.folder() / "x.html"
        return CliCase(
            "cli number --mode",
            ["show", name, "--html", str(html), "--mode", rng.choice(("0", "-3", "7", str(10**12)))],
            culprits=[("mode",)],
            absent=[str(html)],
        )
    grid = rng.choice(("0", "-4", "1001", "5000", "10000", "100000"))
    return CliCase("cli number --grid", ["map", name, "--grid", grid], culprits=[("--grid",)])


def _independent(name: str) -> list[str]:
    _, spec, _ = _robot_files(name)
    return list(spec.get("independent_coordinates") or ["x", "y", "z", "roll", "pitch", "yaw"])


def _case_output(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    folder = ws.folder()
    good_dir = folder / "out"
    good_dir.mkdir()
    (folder / "a_file").write_text("not a directory")
    (folder / "a_dir.png").mkdir()
    bad = rng.choice(("missing dir", "file as dir", "directory", "bad suffix", "same file"))
    command = rng.choice(("map", "response"))
    if command == "map":
        first_option, first = "--out", good_dir / rng.choice(("s.npz", "s.csv"))
        second_option = "--png"
        argv = ["map", name, "--grid", "2", first_option, str(first)]
    else:
        first_option, first = "--csv", good_dir / "r.csv"
        second_option = "--png"
        argv = ["response", name, "--free", "0,0,0,0,0,1e-5", "--samples", "20", first_option, str(first)]
    if bad == "missing dir":
        second = folder / "missing" / "x.png"
    elif bad == "file as dir":
        second = folder / "a_file" / "x.png"
    elif bad == "directory":
        second = folder / "a_dir.png"
    elif bad == "bad suffix":
        second = good_dir / rng.choice(("x.jpg", "x", "x.png.txt"))
    else:
        second = first.with_suffix(".png") if command == "response" else first
        if command == "response":  # same file twice: --csv and --png both naming x.png
            argv[-1] = str(second)
            first = second
    argv += [second_option, str(second)]
    absent = [str(first)] + ([str(second)] if bad != "directory" and second != first else [])
    return CliCase(f"output path ({bad})", argv, culprits=[(second_option,)], absent=absent)


def _case_valid(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    """A valid request (random options inside the documented ranges): exit 0, finite output."""
    folder = ws.folder()
    command = rng.choice(("modes", "modes --json", "response", "map"))
    if command.startswith("modes"):
        argv = ["modes", name, *command.split()[1:], "--normalisation", rng.choice(("unit", "mass"))]
        return CliCase("valid modes", argv, status=0)
    if command == "response":
        out = folder / "r.csv"
        x0 = ",".join(f"{rng.uniform(-1e-4, 1e-4):.3g}" for _ in range(6))
        return CliCase(
            "valid response", ["response", name, f"--free={x0}", "--samples", str(rng.randrange(2, 60)), "--csv", str(out)], status=0, produced=[str(out)]
        )
    out = folder / rng.choice(("m.npz", "m.csv"))
    return CliCase("valid map", ["map", name, "--grid", str(rng.randrange(1, 4)), "--out", str(out)], status=0, produced=[str(out)])


def _flip_bytes(rng: random.Random, data: bytes) -> bytes:
    data = bytearray(data)
    for _ in range(rng.randrange(1, 6)):
        data[rng.randrange(len(data))] = rng.choice((rng.randrange(256), rng.randrange(32, 127)))
    return bytes(data)


def _case_byte_flip(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    """A few random bytes of the spec or the URDF replaced: any outcome but a crash, a traceback
    or a non-finite number; an error names the spec, the URDF or the robot."""
    urdf_text, _, spec_text = _robot_files(name)
    which = rng.choice(("spec", "urdf"))
    if which == "spec":
        spec_path, urdf_path = ws.robot(name, spec_bytes=_flip_bytes(rng, spec_text.encode()))
    else:
        spec_path, urdf_path = ws.robot(name, urdf_bytes=_flip_bytes(rng, urdf_text.encode()))
    return CliCase(f"byte flip ({which})", ["modes", str(spec_path)], status=ANY_STATUS, culprits=[(str(spec_path), str(urdf_path), name)])


_OPTION_VALUES = (
    "0",
    "1",
    "-1",
    "2",
    "1e308",
    "nan",
    "inf",
    "-inf",
    "",
    " ",
    "x",
    "1,2,3",
    "0,0,0,0,0,0",
    "1e-300,0,0,0,0,1e300",
    "x=1",
    "z=0.8",
    "tool_z=1.2",
    "x=0.01,y=nan",
    "compliant",
    "ideal",
    "mass",
    "é",
    "--",
    "-",
    "1" * 400,
    "0x10",
    "1_000",
    "10**9",
)


def _case_random_argv(rng: random.Random, ws: _Workspace, name: str) -> CliCase:
    """A random command line from the real commands and options with hostile values (``show``
    always with ``--html``, so no server starts): any outcome but a crash or a traceback."""
    folder = ws.folder()
    command = rng.choice(("modes", "response", "map", "show", "check", "wrenches"))
    options = {
        "modes": ("--pose", "--model", "--rows", "--normalisation", "--json"),
        "response": ("--pose", "--free", "--force", "--frequency", "--duration", "--samples", "--csv", "--png"),
        "map": ("--grid", "--model", "--rows", "--normalisation", "--out", "--png"),
        "show": ("--pose", "--mode", "--amplitude", "--model"),
        "check": (),
        "wrenches": ("--yaml",),
    }[command]
    robot = rng.choice((name, name, "no_such_robot", str(folder / "missing.yaml"), "", "r" * rng.randrange(200, 5000), str(folder)))
    argv = [command, robot]
    for _ in range(rng.randrange(0, 4)):
        if not options:
            break
        option = rng.choice(options)
        if option == "--json":
            argv.append(option)
        elif option in ("--csv", "--png", "--out", "--yaml"):
            argv += [option, str(folder / rng.choice(("a.csv", "a.png", "a.npz", "a.svg", "a.yaml", "no/a.png", "a")))]
        else:
            argv += [option, rng.choice(_OPTION_VALUES)]
    if command == "show":
        argv += ["--html", str(folder / "show.html")]
    return CliCase(f"random argv ({command})", argv, status=ANY_STATUS, culprits=[])


#: Generators of CLI cases by class (the weight is how often each is drawn).
CLI_GENERATORS: dict[str, tuple[Callable[[random.Random, _Workspace, str], CliCase], int]] = {
    "spec encoding": (_case_encoding, 2),
    "deep nesting": (_case_nesting, 2),
    "alias bomb": (_case_alias_bomb, 2),
    "unknown key": (_case_unknown_key, 3),
    "duplicate key": (_case_duplicate_key, 2),
    "spec number": (_case_spec_number, 4),
    "urdf field": (_case_urdf_field, 2),
    "spec size": (_case_spec_size, 1),
    "urdf mass": (_case_urdf_mass, 2),
    "urdf inertia": (_case_urdf_inertia, 2),
    "urdf origin": (_case_urdf_origin, 2),
    "urdf tree": (_case_urdf_tree, 3),
    "urdf text": (_case_urdf_text, 3),
    "cli number": (_case_cli_number, 4),
    "output path": (_case_output, 2),
    "valid": (_case_valid, 1),
    "byte flip": (_case_byte_flip, 1),
    "random argv": (_case_random_argv, 1),
}


def generate_cli_cases(seed: int, n: int, root: Path, classes: tuple[str, ...] | None = None) -> list[CliCase]:
    """``n`` CLI cases drawn with ``random.Random(seed)``, their files under ``root``.

    Every class is drawn at least once (round-robin first), then by weight.
    """
    rng = random.Random(seed)
    ws = _Workspace(root)
    names = list(classes or CLI_GENERATORS)
    weights = [CLI_GENERATORS[c][1] for c in names]
    order = names[:n] + rng.choices(names, weights, k=max(0, n - len(names)))
    return [CLI_GENERATORS[c][0](rng, ws, rng.choice(ROBOT_NAMES)) for c in order]


# --- running -----------------------------------------------------------------------------------

_WORKER = r"""
import json, os, sys, tempfile, traceback
from spm_vib.cli import main

cases = json.load(open(sys.argv[1]))
with open(sys.argv[2], "w") as report:
    for argv in cases:
        with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
            sys.stdout.flush(); sys.stderr.flush()
            saved = os.dup(1), os.dup(2)
            os.dup2(out.fileno(), 1); os.dup2(err.fileno(), 2)
            try:
                try:
                    status = main(argv)
                except BaseException:
                    traceback.print_exc()
                    status = -1000
            finally:
                sys.stdout.flush(); sys.stderr.flush()
                os.dup2(saved[0], 1); os.dup2(saved[1], 2)
                os.close(saved[0]); os.close(saved[1])
            out.seek(0); err.seek(0)
            record = {"status": status, "stdout": out.read(2_000_000).decode("utf-8", "replace"), "stderr": err.read(2_000_000).decode("utf-8", "replace")}
        report.write(json.dumps(record) + "\n")
        report.flush()
"""


def _env() -> dict[str, str]:
    env = dict(os.environ)
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[name] = "1"
    return env


@dataclass
class CliRun:
    status: int
    stdout: str
    stderr: str


def run_cli_batches(cases: list[CliCase], cwd: Path, workers: int = 2, timeout: float = 600.0) -> list[CliRun]:
    """Run every case through ``spm_vib.cli.main`` in ``workers`` processes (cases dealt round
    robin); a worker that dies reports its remaining cases as status ``-signal`` or ``-2000``."""
    batches = [list(range(w, len(cases), workers)) for w in range(workers)]
    procs = []
    for w, batch in enumerate(batches):
        todo, done = cwd / f"batch{w}.json", cwd / f"batch{w}.jsonl"
        todo.write_text(json.dumps([cases[i].argv for i in batch]))
        procs.append(
            subprocess.Popen([sys.executable, "-c", _WORKER, str(todo), str(done)], cwd=cwd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        )
    results: list[CliRun | None] = [None] * len(cases)
    for w, (batch, proc) in enumerate(zip(batches, procs)):
        try:
            _, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            _, err = proc.communicate()
        lines = (cwd / f"batch{w}.jsonl").read_text().splitlines() if (cwd / f"batch{w}.jsonl").exists() else []
        for k, i in enumerate(batch):
            if k < len(lines):
                record = json.loads(lines[k])
                results[i] = CliRun(record["status"], record["stdout"], record["stderr"])
            else:  # the worker died in (or before) this case
                results[i] = CliRun(proc.returncode if proc.returncode and proc.returncode < 0 else -2000, "", err.decode("utf-8", "replace")[-2000:])
    return results  # type: ignore[return-value]


def run_cli_processes(cases: list[CliCase], cwd: Path, parallel: int = 4, timeout: float = 240.0) -> list[CliRun]:
    """Run each case as its own ``python -m spm_vib.cli`` process, ``parallel`` at a time."""
    results: list[CliRun | None] = [None] * len(cases)
    pending = list(range(len(cases)))
    running: list[tuple[int, subprocess.Popen]] = []
    while pending or running:
        while pending and len(running) < parallel:
            i = pending.pop(0)
            proc = subprocess.Popen([sys.executable, "-m", "spm_vib.cli", *cases[i].argv], cwd=cwd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            running.append((i, proc))
        i, proc = running.pop(0)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = proc.communicate()
            err += b"\n(timed out)"
        results[i] = CliRun(proc.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"))
    return results  # type: ignore[return-value]


# --- checking ----------------------------------------------------------------------------------


def check_cli_result(case: CliCase, run: CliRun) -> list[str]:
    """Every way ``run`` falls short of ``case``; empty if it passes."""
    problems = []
    allowed = (0, 1, 2) if case.status == ANY_STATUS else (case.status,)
    if run.status not in allowed:
        problems.append(f"exit status {run.status}, expected {' or '.join(map(str, allowed))}")
    if "Traceback" in run.stderr:
        problems.append("a traceback on stderr")
    if _NONFINITE.search(run.stdout):
        problems.append(f"non-finite number in stdout: {_NONFINITE.search(run.stdout).group(0)!r}")
    if case.status == 2 or (case.status == ANY_STATUS and run.status == 2):
        lines = run.stderr.splitlines()
        if len(lines) != 1 or not lines[0].startswith("spm-vib: error: "):
            problems.append(f"stderr is not one 'spm-vib: error:' line ({len(lines)} lines)")
        line = lines[0] if lines else ""
        if len(line) > MAX_ERROR_CHARS:
            problems.append(f"error line of {len(line)} characters")
        for alternatives in case.culprits:
            if not any(fragment in line for fragment in alternatives):
                problems.append(f"culprit {' or '.join(map(repr, alternatives))} not named")
        if run.stdout:
            problems.append("output on stdout despite the error")
    for path in case.absent:
        if Path(path).exists():
            problems.append(f"partial output left: {path}")
        leftovers = [p.name for p in Path(path).parent.glob(f".{Path(path).name}*")] if Path(path).parent.is_dir() else []
        if leftovers:
            problems.append(f"temporary files left: {leftovers}")
    for path in case.produced:
        if case.status == 0 and run.status == 0 and not Path(path).is_file():
            problems.append(f"output not written: {path}")
    return problems


# --- API cases ---------------------------------------------------------------------------------

_BAD_SCALARS: tuple[Any, ...] = (float("nan"), float("inf"), -float("inf"), -1.0, "1", None, complex(1, 1), [1.0], True)
_MODELS: dict[str, Any] = {}


def _model(name: str) -> Any:
    """The vibration model of a bundled robot at home (built once per process)."""
    if name not in _MODELS:
        import spm_vib

        _MODELS[name] = spm_vib.vibration_model(spm_vib.load_robot(name))
    return _MODELS[name]


@dataclass
class ApiCase:
    """One API call and what it must do.

    Attributes:
        error: the exception class it must raise (a subclass of SpmVibError), or ``None``: it
            must return, every number of its result finite.
        fragments: what the message must name (each inner tuple: any one of them).
        may_return: the call may instead return a result, every number of it finite (a huge
            but finite input to a linear model need not overflow).
    """

    kind: str
    label: str
    call: Callable[[], Any]
    error: type | None
    fragments: list[tuple[str, ...]] = field(default_factory=list)
    may_return: bool = False


def _finite_everywhere(value: Any) -> bool:
    import numpy as np

    if isinstance(value, dict):
        return all(_finite_everywhere(v) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(_finite_everywhere(v) for v in value)
    if hasattr(value, "__dataclass_fields__"):
        return all(_finite_everywhere(getattr(value, f)) for f in value.__dataclass_fields__)
    if isinstance(value, (float, np.ndarray, np.floating)):
        array = np.asarray(value)
        return array.dtype.kind not in "fc" or bool(np.all(np.isfinite(array)))
    return True


def generate_api_cases(seed: int, n: int) -> list[ApiCase]:
    """``n`` API cases drawn with ``random.Random(seed)`` (every kind at least once)."""
    import numpy as np

    from spm_vib.base.errors import (
        DescriptionError,
        InvalidArgumentError,
        NonFiniteResultError,
        UnknownKeyError,
    )

    rng = random.Random(seed)
    kinds = [
        "vri c1",
        "vri c2",
        "forced_vri amplitude",
        "forced_vri frequency",
        "free_response x0",
        "free_response t",
        "forced_response frequency",
        "gravity",
        "sweep c1",
        "load_description urdf",
        "load_description key",
        "valid",
    ]
    order = kinds[:n] + [rng.choice(kinds) for _ in range(max(0, n - len(kinds)))]
    cases = []
    t = np.linspace(0.0, 0.05, 11)
    for kind in order:
        name = rng.choice(ROBOT_NAMES)
        bad = rng.choice(_BAD_SCALARS)
        if kind in ("vri c1", "vri c2"):
            key = kind.split()[1]
            cases.append(ApiCase(kind, f"{name} vri({key}={bad!r})", lambda n=name, k=key, b=bad: _model(n).vri(**{k: b}), InvalidArgumentError, [(key,)]))
        elif kind == "forced_vri amplitude":
            amplitude = [1.0] * 6
            amplitude[rng.randrange(6)] = rng.choice((float("nan"), float("inf"), "x"))
            if rng.random() < 0.3:
                amplitude = amplitude[:5]
            cases.append(
                ApiCase(
                    kind,
                    f"{name} forced_vri({amplitude!r}, 10)",
                    lambda n=name, a=amplitude: _model(n).forced_vri(a, 10.0),
                    InvalidArgumentError,
                    [("amplitude",)],
                )
            )
        elif kind == "forced_vri frequency":
            frequency = rng.choice((float("nan"), float("inf"), -float("inf"), 1e300, 1e13, "10", None))
            cases.append(
                ApiCase(
                    kind,
                    f"{name} forced_vri(ones, {frequency!r})",
                    lambda n=name, f=frequency: _model(n).forced_vri(np.ones(6), f),
                    InvalidArgumentError,
                    [("frequency",)],
                )
            )
        elif kind == "free_response x0":
            x0 = np.zeros(6)
            x0[rng.randrange(6)] = rng.choice((1e308, -1e308, 1e300))
            error, may_return = NonFiniteResultError, True
            if rng.random() < 0.5:
                x0 = list(x0)
                x0[rng.randrange(6)] = rng.choice((float("nan"), float("inf")))
                error, may_return = InvalidArgumentError, False
            cases.append(
                ApiCase(kind, f"{name} free_response(t, x0 with {x0!r})", lambda n=name, x=x0: _model(n).free_response(t, x), error, [("x0",)], may_return)
            )
        elif kind == "free_response t":
            times = t.copy()
            times[rng.randrange(times.size)] = rng.choice((float("nan"), float("inf")))
            cases.append(
                ApiCase(
                    kind,
                    f"{name} free_response(t with non-finite, 0)",
                    lambda n=name, s=times: _model(n).free_response(s, np.zeros(6)),
                    InvalidArgumentError,
                    [("t",)],
                )
            )
        elif kind == "forced_response frequency":
            frequency = rng.choice((float("nan"), float("inf"), 1e300, -1e300, 1e150))
            cases.append(
                ApiCase(
                    kind,
                    f"{name} forced_response(t, ones, {frequency!r})",
                    lambda n=name, f=frequency: _model(n).forced_response(t, np.ones(6), f),
                    InvalidArgumentError,
                    [("frequency",)],
                )
            )
        elif kind == "gravity":
            choice = rng.choice(("huge", "nan", "short"))
            if choice == "huge":  # a finite but absurd gravity: refused up front, naming the bound
                gravity, error, then_vri = [0.0, 0.0, rng.choice((1e308, -1e308, 1.7e308))], InvalidArgumentError, False
            else:
                gravity = [0.0, 0.0, float("nan")] if choice == "nan" else [0.0, -9.81]
                error, then_vri = InvalidArgumentError, False
            cases.append(
                ApiCase(
                    kind, f"{name} vibration_model(gravity={gravity!r})", lambda n=name, g=gravity, v=then_vri: _gravity_case(n, g, v), error, [("gravity",)]
                )
            )
        elif kind == "sweep c1":
            key = rng.choice(("c1", "c2"))
            cases.append(
                ApiCase(kind, f"{name} sweep_poses({key}={bad!r})", lambda n=name, k=key, b=bad: _sweep_home(n, **{k: b}), InvalidArgumentError, [(key,)])
            )
        elif kind == "load_description urdf":
            root, spec = _tree(name)
            how = rng.choice(("two parents", "mass", "inertia"))
            if how == "two parents":
                child = rng.choice([j.find("child").get("link") for j in root.findall("joint")])
                extra = ET.SubElement(root, "joint", name="extra", type="fixed")
                ET.SubElement(
                    extra,
                    "parent",
                    link=root.findall("link")[0].get("name") if root.findall("link")[0].get("name") != child else root.findall("link")[1].get("name"),
                )
                ET.SubElement(extra, "child", link=child)
                fragment = child
            else:
                link = rng.choice([link for link in root.findall("link") if link.find("inertial") is not None])
                if how == "mass":
                    link.find("inertial/mass").set("value", rng.choice(("nan", "-1", "inf")))
                else:
                    link.find("inertial/inertia").attrib.update(ixx="1", iyy="1", izz="5", ixy="0", ixz="0", iyz="0")
                fragment = link.get("name")
            urdf = ET.tostring(root, encoding="unicode")
            cases.append(
                ApiCase(kind, f"{name} load_description(URDF with {how})", lambda u=urdf, s=spec: _load_description(u, s), DescriptionError, [(fragment,)])
            )
        elif kind == "load_description key":
            urdf, spec, _ = _robot_files(name)
            i = rng.randrange(len(spec["wrenches"]))
            key = _typo(rng, "clearance")
            spec["wrenches"][i].pop("clearance", None)
            spec["wrenches"][i][key] = 1e-3
            cases.append(
                ApiCase(
                    kind,
                    f"{name} load_description(wrenches[{i}].{key})",
                    lambda u=urdf, s=spec: _load_description(u, s),
                    UnknownKeyError,
                    [(key,), (f"wrenches[{i}]",)],
                )
            )
        else:
            what = rng.choice(("vri", "forced_vri", "modes", "damped", "free", "forced"))
            c1, c2 = rng.uniform(0.0, 2.0), rng.uniform(0.0, 2.0)
            force = [rng.uniform(-100, 100) for _ in range(6)]
            frequency = rng.uniform(0.0, 2000.0) * 2 * np.pi

            def call(n=name, w=what, c1=c1, c2=c2, F=force, f=frequency):
                model = _model(n)
                from spm_vib.base.errors import ResonanceError

                try:
                    return {
                        "vri": lambda: model.vri(c1=c1, c2=c2),
                        "forced_vri": lambda: model.forced_vri(F, f),
                        "modes": model.modes,
                        "damped": model.damped_modes,
                        "free": lambda: model.free_response(t, np.array(F) * 1e-7),
                        "forced": lambda: model.forced_response(t, F, f),
                    }[w]()
                except ResonanceError:
                    return None  # an exact resonance is a valid answer too

            cases.append(ApiCase("valid", f"{name} {what}", call, None))
    return cases


def _gravity_case(name: str, gravity: list[float], then_vri: bool) -> Any:
    import spm_vib

    model = spm_vib.vibration_model(_model(name).mechanism, gravity=gravity, configuration=_model(name).configuration)
    return model.vri() if then_vri else model


def _sweep_home(name: str, **options: Any) -> Any:
    import spm_vib

    mechanism = _model(name).mechanism
    return spm_vib.sweep_poses(mechanism, [mechanism.spec.home_pose], progress=False, **options)


def _load_description(urdf: str, spec: dict[str, Any]) -> Any:
    import spm_vib

    return spm_vib.load_description(urdf, spec, source="fuzz-spec")


def check_api_case(case: ApiCase) -> list[str]:
    """Every way the call falls short of ``case``; empty if it passes."""
    from spm_vib.base.errors import SpmVibError

    try:
        result = case.call()
    except SpmVibError as error:
        message = str(error)
        problems = []
        if case.error is None:
            return [f"raised {type(error).__name__}: {message[:200]}"]
        if not isinstance(error, case.error):
            problems.append(f"raised {type(error).__name__}, expected {case.error.__name__}: {message[:200]}")
        if len(message) > MAX_ERROR_CHARS:
            problems.append(f"message of {len(message)} characters")
        for alternatives in case.fragments:
            if not any(fragment in message for fragment in alternatives):
                problems.append(f"{' or '.join(map(repr, alternatives))} not named in {message[:200]!r}")
        return problems
    except Exception as error:  # noqa: BLE001 - any other exception is the finding
        return [f"raised {type(error).__name__} (not an SpmVibError): {str(error)[:200]}"]
    if case.error is not None and not case.may_return:
        return [f"returned without raising {case.error.__name__}"]
    if not _finite_everywhere(result):
        return ["returned a non-finite number"]
    return []
