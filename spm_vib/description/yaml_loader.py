"""Strict, bounded reading of a spec YAML file.

Differences from ``yaml.safe_load``, each a :class:`~spm_vib.base.errors.FileFormatError` or
:class:`~spm_vib.base.errors.UnknownKeyError` naming the file (and the line where there is one):

- the file must be a regular file of at most :data:`MAX_SPEC_BYTES` bytes (checked before it is
  read, so ``/dev/zero`` or a huge file is refused at once);
- the text must be UTF-8 (an optional byte-order mark is accepted); a bad byte is reported with
  its offset;
- nesting deeper than :data:`MAX_DEPTH` collections is refused while composing (PyYAML's
  composer would otherwise recurse until ``RecursionError``);
- at most :data:`MAX_ALIASES` aliases (``*name``), and the document expanded through its aliases
  may hold at most :data:`MAX_EXPANDED_NODES` nodes (an "alias bomb" is refused before it is
  ever expanded);
- a key repeated in one mapping is an error (PyYAML keeps the last one silently).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from ..base.errors import DescriptionError, FileFormatError, UnknownKeyError

__all__ = ["MAX_ALIASES", "MAX_DEPTH", "MAX_EXPANDED_NODES", "MAX_SPEC_BYTES", "load_yaml_bytes", "load_yaml_file", "read_limited"]

#: Largest spec file read (bytes). The bundled specs are under 10 kB.
MAX_SPEC_BYTES = 1_000_000
#: Deepest nesting of mappings and sequences (a spec needs 4).
MAX_DEPTH = 50
#: Most aliases in one document.
MAX_ALIASES = 200
#: Most nodes of the document once every alias is expanded.
MAX_EXPANDED_NODES = 200_000
#: Longest excerpt of a parser's message kept in ours (characters).
MAX_REASON_CHARS = 200


def read_limited(path: str | Path, limit: int, source: str, field: str = "", what: str = "file") -> bytes:
    """The bytes of the regular file ``path``, refusing anything larger than ``limit`` bytes.

    Args:
        source, field: named in the error (e.g. the spec file and its ``urdf`` field).
        what: what the file is, for the message.

    Raises:
        FileFormatError: the path has a NUL byte, is not a regular file, or is too large.
        DescriptionError: the file is missing or unreadable.
    """
    text = str(path)
    if "\x00" in text:
        raise FileFormatError(source, field, f"the {what} path contains a NUL byte")
    try:
        info = os.stat(text)
        if not stat.S_ISREG(info.st_mode):
            raise FileFormatError(source, field, f"{_short(text)} is not a regular file (a {what} must be one)")
        if info.st_size > limit:
            raise FileFormatError(source, field, f"{_short(text)} is {info.st_size} bytes; a {what} may be at most {limit} bytes")
        with open(text, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:  # missing or unreadable: not a format problem
        raise DescriptionError(source, field, f"cannot read the {what} {_short(text)} ({error.strerror or error})") from None
    if len(data) > limit:
        raise FileFormatError(source, field, f"{_short(text)} is larger than {limit} bytes, the limit for a {what}")
    return data


def decode_utf8(data: bytes, source: str, field: str = "", what: str = "file") -> str:
    """``data`` as UTF-8 text (a leading byte-order mark dropped).

    Raises:
        FileFormatError: naming the offset of the first byte that is not UTF-8.
    """
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        raise FileFormatError(
            source, field, f"the {what} is not UTF-8 text: byte 0x{data[error.start]:02x} at offset {error.start} (line {line}) ({error.reason})"
        ) from None


def _short(text: str, limit: int = 120) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


class _StrictLoader(yaml.SafeLoader):
    """A SafeLoader that bounds depth and aliases and refuses duplicate keys."""

    def __init__(self, stream: str, source: str) -> None:
        super().__init__(stream)
        self.source = source
        self.depth = 0
        self.aliases = 0

    def compose_node(self, parent: Node | None, index: Any) -> Node:
        if self.check_event(yaml.AliasEvent):
            self.aliases += 1
            if self.aliases > MAX_ALIASES:
                mark = self.peek_event().start_mark
                raise FileFormatError(self.source, "", f"more than {MAX_ALIASES} YAML aliases (line {mark.line + 1}); a spec needs none")
            return super().compose_node(parent, index)
        if self.check_event(yaml.SequenceStartEvent, yaml.MappingStartEvent):
            self.depth += 1
            if self.depth > MAX_DEPTH:
                mark = self.peek_event().start_mark
                raise FileFormatError(self.source, "", f"YAML nested deeper than {MAX_DEPTH} levels (line {mark.line + 1})")
            try:
                return super().compose_node(parent, index)
            finally:
                self.depth -= 1
        return super().compose_node(parent, index)

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if isinstance(key_node, ScalarNode):
                key = self.construct_object(key_node)
                try:
                    hash(key)
                except TypeError:
                    continue  # SafeConstructor reports an unhashable key itself
                if key in seen and key_node.tag != "tag:yaml.org,2002:merge":
                    raise UnknownKeyError(
                        self.source,
                        _short(str(key), 60),
                        f"key given twice in one mapping (lines {seen[key] + 1} and {key_node.start_mark.line + 1}); YAML would keep only the last",
                    )
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


def _expanded_size(root: Node, source: str) -> int:
    """Nodes of the document with every alias expanded, counted without expanding it (each
    distinct node is sized once); refuses past :data:`MAX_EXPANDED_NODES`."""
    sizes: dict[int, int] = {}
    # iterative post-order walk: the graph can be deep (up to MAX_DEPTH) and shared
    stack: list[tuple[Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        if id(node) in sizes:
            continue
        if isinstance(node, SequenceNode):
            children = list(node.value)
        elif isinstance(node, MappingNode):
            children = [n for pair in node.value for n in pair]
        else:
            children = []
        if not children_done:
            stack.append((node, True))
            stack.extend((child, False) for child in children if id(child) not in sizes)
            continue
        total = 1 + sum(sizes.get(id(child), 0) for child in children)
        if total > MAX_EXPANDED_NODES:
            raise FileFormatError(source, "", f"the YAML expands through its aliases to more than {MAX_EXPANDED_NODES} nodes (an alias bomb?)")
        sizes[id(node)] = total
    return sizes[id(root)]


def load_yaml_bytes(data: bytes, source: str) -> Any:
    """Parse one YAML document from ``data`` strictly (see the module docstring).

    Raises:
        FileFormatError, UnknownKeyError: naming ``source``.
    """
    if len(data) > MAX_SPEC_BYTES:
        raise FileFormatError(source, "", f"is {len(data)} bytes; a spec may be at most {MAX_SPEC_BYTES} bytes")
    text = decode_utf8(data, source, what="spec file")
    loader = None
    try:
        loader = _StrictLoader(text, source)  # its reader already rejects control characters
        root = loader.get_single_node()
        if root is None:
            return None
        _expanded_size(root, source)
        return loader.construct_document(root)
    except yaml.YAMLError as error:
        raise FileFormatError(source, "", f"is not valid YAML ({_yaml_reason(error)})") from None
    except RecursionError:  # a safety net: the depth bound should make this unreachable
        raise FileFormatError(source, "", f"YAML nested too deep (the limit is {MAX_DEPTH} levels)") from None
    finally:
        if loader is not None:
            loader.dispose()


def load_yaml_file(path: str | Path) -> Any:
    """Read ``path`` (at most :data:`MAX_SPEC_BYTES` bytes) and parse it strictly.

    Raises:
        FileFormatError, UnknownKeyError: naming the file.
    """
    source = str(path)
    return load_yaml_bytes(read_limited(path, MAX_SPEC_BYTES, source, what="spec file"), source)


def _yaml_reason(error: yaml.YAMLError) -> str:
    """PyYAML's message on one line, at most :data:`MAX_REASON_CHARS` characters."""
    if isinstance(error, yaml.MarkedYAMLError):
        parts = [error.context, error.problem]
        mark = error.problem_mark or error.context_mark
        reason = "; ".join(p for p in parts if p)
        if mark is not None:
            reason += f" at line {mark.line + 1}, column {mark.column + 1}"
    else:
        reason = str(error)
    return _short(" ".join(reason.split()), MAX_REASON_CHARS)
