"""The ``gaitstats`` command-line tool: one sub-command per module in :mod:`gaitstats.commands`."""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from gaitstats import __version__
from gaitstats.errors import GaitDataError

__all__ = ["main"]

# Sub-command modules, imported lazily so that `gaitstats --help` stays fast.
_COMMANDS = (
    "validate",
    "inspect",
    "simulate",
    "kantz",
    "toe_off_lyapunov",
    "stats",
    "controller",
    "impedance",
    "import_fukuchi",
)
#: Command groups: a module with ``GROUP = "import"`` is ``gaitstats import <NAME>``.
_GROUPS = {"import": "convert another lab's export into a gaitstats subject folder (docs/raw-data.md)"}


def _load_commands():
    return [importlib.import_module(f"gaitstats.commands.{name}") for name in _COMMANDS]


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser with every available sub-command."""
    parser = argparse.ArgumentParser(prog="gaitstats", description=__doc__)
    parser.add_argument("--version", action="version", version=f"gaitstats {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    groups = {}
    for module in _load_commands():
        group = getattr(module, "GROUP", None)
        if group is not None and group not in groups:
            g = sub.add_parser(group, help=_GROUPS[group], description=_GROUPS[group])
            groups[group] = g.add_subparsers(dest=f"{group}_command", required=True, metavar="FORMAT")
        p = (groups[group] if group else sub).add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    print(f"warning: {message}", file=sys.stderr if file is None else file)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 1 bad data, 2 bad usage)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    warnings.showwarning = _one_line_warning
    try:
        return int(args._run(args) or 0)
    except GaitDataError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        print(f"error: {exc.filename}: {exc.strerror}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
