"""The ``ltf`` command line.

Each subcommand lives in the module that owns its job and provides two functions,
``add_arguments(parser)`` and ``main(args) -> int``; this module only dispatches, importing the
subcommand's module when it runs so that ``ltf --help`` stays fast.

Every command follows the same contract (``docs/cli.md``):

* exit status 0 success, 1 a check failed (a witness that does not stand, a figure that cannot be
  drawn here, ...), 2 bad input -- a usage error, an unreadable or malformed file, an output path that
  is refused -- always as **one line** on standard error, never a traceback; 130 on SIGINT, 143 on
  SIGTERM (temporary files removed, previous outputs left as they were);
* outputs are written by :mod:`oracles.outputs` (never renamed over a device, FIFO or symlink).
"""

from __future__ import annotations

import argparse
import importlib
import signal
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


class Parser(argparse.ArgumentParser):
    """argparse with usage errors as one line (``ltf verify: error: argument --jobs: ...``), exit 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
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
    ``ValueError`` of the project naming the file and field), an output refused, a full disk -- is one
    line on standard error and exit status 2, never a traceback; SIGINT is exit status 130, SIGTERM
    143 (temporary files removed).  The signal handlers in place before are restored on return."""
    from oracles.outputs import install_signal_handlers, restore_signal_handlers

    old = install_signal_handlers()  # SIGTERM removes the temporary files and ends the command (143)
    try:
        return _run(argv)
    finally:
        restore_signal_handlers(old)


def _run(argv: list[str] | None) -> int:
    from oracles.outputs import Terminated, remove_temporaries

    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # a usage error (one line, status 2) or --help (0)
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    try:
        return int(importlib.import_module(args._module).main(args) or 0)
    except KeyboardInterrupt:
        remove_temporaries()
        print(f"ltf {args.command}: interrupted (SIGINT); previous outputs left as they were", file=sys.stderr)
        return 130
    except Terminated as exc:
        name = signal.Signals(exc.signum).name
        print(f"ltf {args.command}: interrupted ({name}); previous outputs left as they were", file=sys.stderr)
        return 128 + int(exc.signum)
    except BrokenPipeError:  # `ltf ... | head`
        sys.stderr.close()
        return 0
    except _input_errors() as exc:
        print(f"ltf {args.command}: {_one_line(exc)}", file=sys.stderr)
        return 2
    except MemoryError:
        print(f"ltf {args.command}: out of memory; a smaller input or horizon is needed", file=sys.stderr)
        return 2


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    if isinstance(exc, OSError) and exc.strerror:
        text = f"{str(exc.filename) + ': ' if exc.filename else ''}{exc.strerror}"
    return text[:2000]


def _input_errors() -> tuple[type[BaseException], ...]:
    """The typed errors that mean bad input (not a bug)."""
    from estimators.errors import InputError
    from oracles.files import CaseFormatError
    from oracles.outputs import OutputError
    from theorems.engine.witness import WitnessError

    return (InputError, CaseFormatError, WitnessError, OutputError, OSError)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
