"""``ltf reproduce``: draw the thesis's figures from the printed configurations, with their claims' verdicts.

``ltf reproduce FIGURE [--out FILE]`` draws one figure of :data:`theorems.app.figures.FIGURES`
(``3.1``-``3.4``, ``4.1``, ``4.2``, ``6.1``, ``7.2``-``7.4``, the chapter-8 examples ``8.ex2``-``8.ex4``)
from its scenario's printed configurations, with the labelled variants beside a
printed configuration that breaks a hypothesis, and prints the claims measured on it with their
verdicts: computed now at ``--budget`` (quick by default), or read from a saved report
(``--report FILE``), or not at all (``--no-verdicts``).  ``ltf reproduce --all --out DIR`` writes
every available figure as ``DIR/figure-<name>.png``; ``--list`` lists them.

Outputs are written by :mod:`oracles.outputs` (checked before any drawing: a device or FIFO is
written through, a symlink followed, a folder refused); ``--report`` is read as ``ltf report`` reads
reports (a regular file, bounded, every field checked).  An option that does not apply (``--budget``
with ``--report`` or ``--no-verdicts``, anything but ``--list`` itself with ``--list``) is refused.

Exit codes: 0 written; 1 a figure could not be drawn in this installation (an estimator it needs
is not importable; ``--all`` draws the others); 2 bad usage, an unknown figure, a bad report, an
output that cannot be written, or a figure that is not available yet ("not available yet: <reason>"),
one line.  Caps: ``--horizon`` at most :data:`theorems.app.cmd_simulate.MAX_HORIZON` samples.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

__all__ = ["add_arguments", "main", "verdicts_for"]


class UsageError(ValueError):
    """Bad command-line input (exit code 2)."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    from theorems.app.args import MAX_SEED, integer
    from theorems.app.cmd_simulate import MAX_HORIZON

    p.epilog = (
        "Exit status: 0 written, 1 a figure cannot be drawn here, 2 bad usage, a bad report or an output that "
        f"cannot be written (one line). Caps: --horizon 1..{MAX_HORIZON}, --seed 0..2^63-1."
    )
    p.add_argument("figure", nargs="?", help="figure name as printed, e.g. 3.3 (see --list)")
    p.add_argument("--all", action="store_true", help="every available figure, into the directory --out")
    p.add_argument("--out", metavar="PATH", help="output file (default figure-<name>.png); with --all a directory")
    p.add_argument("--list", action="store_true", help="list the figures and the claims measured on them, then exit")
    p.add_argument(
        "--seed",
        type=integer(0, MAX_SEED, what="a seed"),
        help="seed of the input and noise of the drawn run (default 0)",
    )
    p.add_argument(
        "--horizon",
        type=integer(1, MAX_HORIZON, what="a number of samples"),
        metavar="K",
        help=f"shorter run than the scenario's (the title says so; at most {MAX_HORIZON})",
    )
    p.add_argument(
        "--budget", choices=("quick", "standard", "deep"), help="budget of the claims' checks (default quick)"
    )
    p.add_argument("--report", metavar="REPORT.json", help="take the claims' verdicts from this ltf verify report")
    p.add_argument("--no-verdicts", action="store_true", help="list the claims measured on it without verdicts")


def _label(c: dict[str, Any]) -> str:
    v = c["verdict"]
    below = [x for x in c.get("rests_on", []) if x != c.get("id")]
    if below:
        v += " (rests on " + ", ".join(below) + ")"
    elif c.get("own_verdict") and c["own_verdict"] != v:
        v += f" (own: {c['own_verdict']})"
    if c.get("proof_gap"):
        v += " (proof gap)"
    if c.get("variant"):
        v += " [variant]"
    return v


def verdicts_for(ids: list[str], *, budget: str, seed: int, report: str | None) -> dict[str, str]:
    """Verdict label per claim id: from ``report`` if given, else computed by running the claims."""
    if report:
        from theorems.app.site.model import ReportError, load_report

        try:
            rep = load_report(report)
        except ReportError as exc:
            raise UsageError(str(exc)) from None
        by_id = {c["id"]: c for c in rep["claims"]}
        return {i: (_label(by_id[i]) if i in by_id else "not in the report") for i in ids}
    from theorems.engine.claims import load_all
    from theorems.engine.report import claim_json
    from theorems.engine.run import run_claims

    reg = load_all()
    rep = run_claims(reg.select(ids=ids), budget=budget, seed=seed, witness_dir=None, requested=ids)
    return {r.claim.id: _label(claim_json(r)) for r in rep.results if r.claim.id in ids}


def _describe(fig: Any) -> list[str]:
    lines = [f"{fig.title} (section {fig.section}): {' '.join(fig.caption.split())}"]
    for name in fig.scenarios:
        drawn = fig.configurations(name)
        printed = [k for k, v in drawn if not v]
        lines.append(f"  scenario {name}: printed configurations {', '.join(printed)}")
        for k, why in drawn:
            if why:
                lines.append(f"  labelled variant (not the thesis) {k}: drawn beside it because {why}")
    return lines


def _draw(fig: Any, out: Path, args: argparse.Namespace, claims: list[str]) -> None:
    for line in _describe(fig):
        print(line)
    path = fig.build(out, seed=args.seed, horizon=args.horizon)
    print(f"  written to {path}")
    if not claims:
        print("  claims measured on it: none registered")
        return
    if args.no_verdicts:
        print("  claims measured on it: " + ", ".join(claims))
        return
    src = f"report {args.report}" if args.report else f"computed now at the {args.budget} budget, seed {args.seed}"
    print(f"  claims measured on it ({src}):")
    verdicts = verdicts_for(claims, budget=args.budget, seed=args.seed, report=args.report)
    width = max(len(i) for i in claims)
    for i in claims:
        print(f"    {i:<{width}}  {verdicts.get(i, 'not run')}")


def main(args: argparse.Namespace) -> int:
    from oracles.outputs import OutputError, check_folder
    from theorems.app.args import not_applicable
    from theorems.app.cmd_simulate import UnavailableError, check_figure_path
    from theorems.app.cmd_simulate import UsageError as SimulateUsage
    from theorems.app.figures import FIGURES, FigureError, claims_on, figure
    from theorems.engine.claims import load_all

    try:
        if args.list:
            not_applicable(
                args, ["figure", "all", "out", "seed", "horizon", "budget", "report", "no_verdicts"], "with --list"
            )
        if args.report or args.no_verdicts:
            not_applicable(args, ["budget"], "with --report or --no-verdicts (no claim is run)")
        if args.report and args.no_verdicts:
            raise UsageError("--report and --no-verdicts exclude each other")
        args.seed = args.seed or 0
        args.budget = args.budget or "quick"
        if args.report:
            verdicts_for([], budget=args.budget, seed=args.seed, report=args.report)  # read and checked now
        if args.list:
            reg = load_all()
            for fig in FIGURES.values():
                state = "available" if fig.available else f"not available yet: {fig.pending}"
                print(f"{fig.name}: {fig.title}, section {fig.section} -- {state}")
                ids = claims_on(fig, reg)
                if ids:
                    print("  claims measured on it: " + ", ".join(ids))
            return 0
        if args.all == bool(args.figure):
            raise UsageError("give one FIGURE or --all (see --list)")
        if args.all:
            if not args.out:
                raise UsageError("--all needs --out DIR")
            try:
                outdir = check_folder(args.out, what="--out")
            except OutputError as exc:
                raise UsageError(str(exc)) from None
            reg = load_all()
            status = 0
            for fig in FIGURES.values():
                if not fig.available:
                    print(f"{fig.title}: not available yet: {fig.pending}")
                    continue
                try:
                    _draw(fig, outdir / f"figure-{fig.name}.png", args, claims_on(fig, reg))
                except UnavailableError as exc:
                    print(f"{fig.title}: cannot be drawn in this installation: {exc}")
                    status = 1
            return status
        fig = figure(args.figure)
        if not fig.available:
            print(f"ltf reproduce: {fig.title}: not available yet: {fig.pending}", file=sys.stderr)
            return 2
        out = Path(args.out or f"figure-{fig.name}.png")
        check_figure_path(out, what="--out")
        _draw(fig, out, args, claims_on(fig, load_all()))
    except (UsageError, SimulateUsage, FigureError, ValueError) as exc:
        print(f"ltf reproduce: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except UnavailableError as exc:
        print(f"ltf reproduce: cannot be drawn in this installation: {exc}", file=sys.stderr)
        return 1
    return 0
