"""The ``ltf`` command line.

Each subcommand lives in the module that owns its job and provides two functions,
``add_arguments(parser)`` and ``main(args) -> int``; this module only dispatches, importing the
subcommand's module when it runs so that ``ltf --help`` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys

__all__ = ["main", "SUBCOMMANDS"]

#: name -> (module, one-line help)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "simulate": ("theorems.simulate", "run the thesis's scenarios and report reconvergence"),
    "list": ("theorems.cmd_list", "list the thesis's claims"),
    "show": ("theorems.cmd_show", "show one claim: declaration, relations, how it is checked"),
    "verify": ("theorems.cmd_verify", "check the thesis's claims and report computed verdicts"),
    "replay": ("theorems.cmd_replay", "recompute a refutation witness; exit 0 iff it stands"),
    "strd": ("oracles.strd", "NIST StRD linear regression: LRE of the reference RLS and of float64"),
    "conform": ("oracles.conform", "conformance test vectors and trace checking for implementations in any language"),
    "excitation": (
        "oracles.excitation.cli",
        "chapter 7: PE, GPE, WPE, MEOP certificates; generate and check counterexamples",
    ),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ltf",
        description="Learning to Forget: the thesis's claims checked by machine, and its estimators.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module, help_) in SUBCOMMANDS.items():
        try:
            mod = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise
            continue  # a subcommand whose module has not landed yet
        p = sub.add_parser(name, help=help_, description=help_)
        mod.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    return int(importlib.import_module(args._module).main(args) or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
