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
    "simulate": ("theorems.app.cmd_simulate", "run the thesis's scenarios and report reconvergence"),
    "list": ("theorems.app.cmd_list", "list the thesis's claims"),
    "show": ("theorems.app.cmd_show", "show one claim: declaration, relations, how it is checked"),
    "verify": ("theorems.app.cmd_verify", "check the thesis's claims and report computed verdicts"),
    "replay": ("theorems.app.cmd_replay", "recompute a refutation witness; exit 0 iff it stands"),
    "report": ("theorems.app.cmd_report", "the reviewer's site: static HTML pages, graphs and search from reports"),
    "reproduce": ("theorems.app.cmd_reproduce", "draw the thesis's figures and print the claims measured on them"),
    "docs": ("theorems.app.cmd_docs", "the generated documentation of the claims: docs/thesis from a run or a report"),
    "strd": ("oracles.strd", "NIST StRD linear regression: LRE of the reference RLS and of float64"),
    "conform": (
        "oracles.conformance.conform",
        "conformance test vectors and trace checking for implementations in any language",
    ),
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
    """Run one subcommand.  Bad input -- a file or an argument that breaks its rules (a typed
    ``ValueError`` of the project naming the file and field) -- is one line on standard error and exit
    status 2, never a traceback; an interrupt is exit status 130."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    try:
        return int(importlib.import_module(args._module).main(args) or 0)
    except KeyboardInterrupt:
        print(f"ltf {args.command}: interrupted", file=sys.stderr)
        return 130
    except _input_errors() as exc:
        print(f"ltf {args.command}: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `ltf ... | head`
        sys.stderr.close()
        return 0


def _input_errors() -> tuple[type[BaseException], ...]:
    """The typed errors that mean bad input (not a bug)."""
    from estimators.errors import InputError
    from oracles.files import CaseFormatError
    from theorems.engine.witness import WitnessError

    return (InputError, CaseFormatError, WitnessError, OSError)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
