"""Every option has one API keyword, one CLI flag, one default and one meaning: those of
:data:`spm_vib.base.options.OPTIONS`, which every entry point and command is held to here.

The API side is read from the signatures (``inspect``), the CLI side from the parser's actions;
neither is written in this file, so a renamed keyword, a flag spelt another way, a changed
default or help text, or a new entry point that takes a listed option without being listed,
fails a test.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
from pathlib import Path

import pytest

from spm_vib.base.options import OPTIONS, Option, option, options_markdown
from spm_vib.cli.parser import build_parser

KEYWORDS = {o.keyword for o in OPTIONS}
REPOSITORY = Path(__file__).resolve().parents[1]


def _entry_point(path: str) -> object:
    """``spm_vib.<path>``: a function, or a method as ``module.Class.method``."""
    module_path, _, name = path.rpartition(".")
    try:
        return getattr(importlib.import_module(f"spm_vib.{module_path}"), name)
    except ModuleNotFoundError:
        module_path, _, owner = module_path.rpartition(".")
        return getattr(getattr(importlib.import_module(f"spm_vib.{module_path}"), owner), name)


def _commands() -> dict[str, argparse.ArgumentParser]:
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def _api_cases() -> list[tuple[Option, str]]:
    return [(o, path) for o in OPTIONS for path in o.api]


@pytest.mark.parametrize(("entry", "path"), _api_cases(), ids=lambda v: v.keyword if isinstance(v, Option) else v)
def test_every_api_entry_point_takes_the_option_by_its_keyword_and_default(entry: Option, path: str):
    parameter = inspect.signature(_entry_point(path)).parameters.get(entry.keyword)
    assert parameter is not None, f"{path} does not take {entry.keyword}="
    assert parameter.kind is inspect.Parameter.KEYWORD_ONLY, f"{path}: {entry.keyword} is not keyword-only"
    assert parameter.default == entry.default and type(parameter.default) is type(entry.default), (path, parameter.default, entry.default)
    doc = inspect.getdoc(_entry_point(path)) or ""
    assert entry.keyword in doc, f"{path}'s docstring does not say what {entry.keyword} is"


def test_no_entry_point_takes_a_listed_option_unlisted():
    """An entry point of the table that takes another option's keyword must be listed for it."""
    paths = {path for o in OPTIONS for path in o.api}
    missing = [
        f"{path} takes {name}= but OPTIONS does not list it there"
        for path in sorted(paths)
        for name in inspect.signature(_entry_point(path)).parameters
        if name in KEYWORDS and path not in option(name).api
    ]
    assert not missing, "\n".join(missing)


@pytest.mark.parametrize(("entry", "command"), [(o, c) for o in OPTIONS for c in o.commands], ids=lambda v: v.keyword if isinstance(v, Option) else v)
def test_every_command_offers_the_option_by_its_flag_default_and_meaning(entry: Option, command: str):
    actions = {a.dest: a for a in _commands()[command]._actions}
    action = actions.get(entry.keyword)
    assert action is not None, f"spm-vib {command} has no {entry.flag}"
    assert action.option_strings == [entry.flag]
    assert action.default == entry.default and action.help == entry.help()
    assert (tuple(action.choices) if action.choices is not None else None) == entry.choices


def test_no_command_offers_an_option_under_another_name_or_unlisted():
    """Every flag of every command whose destination is an option keyword is that option's flag,
    and the command is listed for it; and no command spells an option's keyword another way."""
    wrong = []
    for command, parser in _commands().items():
        for action in parser._actions:
            if action.dest in KEYWORDS:
                o = option(action.dest)
                if action.option_strings != [o.flag] or command not in o.commands:
                    wrong.append(f"spm-vib {command} {action.option_strings} -> {action.dest}")
            for flag in action.option_strings:
                name = flag.lstrip("-").replace("-", "_")
                if name in KEYWORDS and action.dest != name:
                    wrong.append(f"spm-vib {command} {flag} stores {action.dest}, not {name}")
    assert not wrong, "\n".join(wrong)


#: The one flag that does not spell its keyword: ``--set PATH=VALUE`` gives one entry of
#: ``load_robot``'s ``parameters`` mapping per use (the issue's own names for both).
FLAGS_OF_THEIR_OWN = {"parameters": "--set"}


def test_the_flags_spell_the_keywords():
    for o in OPTIONS:
        if o.flag is not None:
            assert o.flag == FLAGS_OF_THEIR_OWN.get(o.keyword, "--" + o.keyword.replace("_", "-")), o


def test_the_docs_page_of_options_is_the_table():
    """docs/options.md holds the marker the site's hook replaces by :func:`options_markdown`, and
    the table names every option with its flag and default."""
    page = (REPOSITORY / "docs" / "options.md").read_text(encoding="utf-8")
    hooks = (REPOSITORY / "tools" / "docs" / "hooks.py").read_text(encoding="utf-8")
    assert "<!-- options-table -->" in page and "options_markdown()" in hooks
    table = options_markdown().splitlines()
    assert len(table) == 2 + len(OPTIONS)
    for o, row in zip(OPTIONS, table[2:]):
        assert row.startswith(f"| `{o.keyword}=` | {f'`{o.flag}`' if o.flag else '(API only)'} | `{o.default!r}` |"), row
