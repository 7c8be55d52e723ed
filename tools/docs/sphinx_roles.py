"""Griffe extension for the documentation site: the docstrings' Sphinx roles become links.

spm_vib's docstrings name other objects as Sphinx does (``:func:`~spm_vib.sweeps.sweep.sweep_poses```,
``:mod:`.tool_point```, ``:class:`Mechanism```). mkdocstrings links with Markdown references
instead, so this extension rewrites each role, once the whole package is loaded:

- a target that resolves to an object of spm_vib that the API pages render (public, every
  part of its path public) becomes a cross-reference ``[`name`][canonical.path]``, which
  mkdocs-autorefs resolves (and, under ``mkdocs build --strict``, fails the build if it cannot);
- a target that resolves to a private object of spm_vib is shown as code, without a link;
- a target outside spm_vib (numpy, Pinocchio, the standard library) is shown as code;
- a target that names spm_vib (``spm_vib.`` or a leading dot) but resolves to nothing is a
  warning, which fails the strict build: a stale module path or a misspelt name.

The docstrings also document parameters that share a meaning together (``M, K, C: ...`` in an
``Args:`` section); Google style, as griffe reads it, has one name an entry, so such an entry
is given to each of its names, with the same text.

Resolution follows Sphinx's: a leading ``~`` shows only the last part; a leading ``.`` or an
unqualified name is looked up in the object's own scope, then each enclosing one (class,
module, package) up to ``spm_vib``.
"""

from __future__ import annotations

import logging
import re

from griffe import Extension, Object

ROLE = re.compile(r":(?:py:)?(?:func|class|meth|mod|attr|data|obj|exc|const):`(~?)([^`<>]+?)`")
SECTION = re.compile(r"^(\s*)(Args|Arguments|Parameters|Keyword Args|Other Parameters):\s*$")
GROUP = re.compile(r"^(\s+)([A-Za-z_]\w*(?:,\s*[A-Za-z_]\w*)+):(.*)$")
ROOT = "spm_vib"
logger = logging.getLogger("mkdocs.plugins.spm_vib_docs")


def _lookup(pkg: Object, path: str) -> Object | None:
    """The object at dotted ``path`` (absolute, from ``spm_vib``), following aliases; None if absent."""
    if path == ROOT:
        return pkg
    if not path.startswith(ROOT + "."):
        return None
    try:
        obj = pkg[path[len(ROOT) + 1 :]]
    except Exception:  # griffe raises KeyError, or an alias error for an unresolvable import
        return None
    try:
        return obj.final_target if obj.is_alias else obj
    except Exception:
        return None


def split_grouped_parameters(text: str) -> str:
    """Each ``a, b: text`` entry of an ``Args:`` section as entries ``a: text`` and ``b: text``."""
    lines = text.split("\n")
    out: list[str] = []
    section_indent: int | None = None
    i = 0
    while i < len(lines):
        line = lines[i]
        header = SECTION.match(line)
        if header:
            section_indent = len(header.group(1))
            out.append(line)
            i += 1
            continue
        if section_indent is not None and line.strip() and len(line) - len(line.lstrip()) <= section_indent:
            section_indent = None  # the section ended
        group = GROUP.match(line) if section_indent is not None else None
        if group is None:
            out.append(line)
            i += 1
            continue
        indent = len(group.group(1))
        entry = [group.group(3)]
        i += 1
        while i < len(lines) and (not lines[i].strip() or len(lines[i]) - len(lines[i].lstrip()) > indent):
            if not lines[i].strip() and (i + 1 >= len(lines) or len(lines[i + 1]) - len(lines[i + 1].lstrip()) <= indent):
                break
            entry.append("\n" + lines[i])
            i += 1
        for name in (part.strip() for part in group.group(2).split(",")):
            out.append(f"{group.group(1)}{name}:" + "".join(entry))
    return "\n".join(out)


def _scopes(obj: Object) -> list[str]:
    """The dotted paths of the object's own scope and each enclosing one, innermost first."""
    scope = obj if (obj.is_module or obj.is_class) else obj.parent
    paths = []
    while scope is not None:
        paths.append(scope.path)
        scope = scope.parent
    return paths


def _rendered(obj: Object) -> bool:
    """Whether the API pages show ``obj``: its path and each part of it public."""
    parts = obj.path.split(".")
    return not any(part.startswith("_") and not (part.startswith("__") and part.endswith("__")) for part in parts[1:])


def resolve(pkg: Object, where: Object, target: str) -> tuple[Object | None, bool]:
    """(object, names_spm_vib) for a role's ``target`` written in ``where``'s docstring."""
    relative = target.startswith(".")
    name = target.lstrip(".")
    if target.startswith(ROOT + ".") or target == ROOT:
        return _lookup(pkg, target), True
    for scope in _scopes(where):
        found = _lookup(pkg, f"{scope}.{name}")
        if found is not None:
            return found, True
    return None, relative


class SphinxRoles(Extension):
    """Rewrite the Sphinx roles of every docstring in spm_vib (see the module docstring)."""

    def on_package(self, *, pkg: Object, **kwargs) -> None:
        if pkg.path != ROOT:
            return
        self._walk(pkg, pkg, set())

    def _walk(self, pkg: Object, obj: Object, seen: set[str]) -> None:
        if obj.path in seen:
            return
        seen.add(obj.path)
        if obj.docstring is not None:
            text = split_grouped_parameters(obj.docstring.value)
            obj.docstring.value = ROLE.sub(lambda match: self._replace(pkg, obj, match), text)
        for member in list(obj.members.values()):
            if member.is_alias:
                continue
            self._walk(pkg, member, seen)

    def _replace(self, pkg: Object, where: Object, match: re.Match) -> str:
        short, target = match.group(1) == "~", match.group(2).strip()
        shown = target.lstrip(".").rsplit(".", 1)[-1] if short else target.lstrip(".")
        found, names_spm_vib = resolve(pkg, where, target)
        if found is None:
            if names_spm_vib:
                logger.warning("%s: docstring names %r, which is no object of spm_vib", where.path, target)
            return f"`{shown}`"
        if not _rendered(found):
            return f"`{shown}`"
        return f"[`{shown}`][{found.path}]"
