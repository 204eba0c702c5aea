"""``ltf report --html DIR [REPORT.json ...]``: the reviewer's site, built from ltf verify reports.

With report files (``ltf verify --format json``), the first is the primary report (its evidence is
shown) and every report adds its verdicts to each claim's table of runs (e.g. quick, standard and
deep runs side by side).  Without one, ``ltf verify`` runs first (``--budget``, ``--chapter``,
``--claim``, ``--seed``, ``--witness-dir``, ``--jobs`` as for ``ltf verify``) and its report is the
site's.

The thesis text is found as the other commands find it (``../shared`` or ``$LTF_SHARED``; ``--thesis``
overrides).  ``--figures`` also draws the reproducible figures into the site (``ltf reproduce``;
about a minute here); without it the figures page says how to draw each one.

Witness files are copied into the site only from the witness folder (``--witness-dir``, default
``witnesses``: the folder ``ltf verify`` wrote them to), looked up by file name: a path inside a report
is never opened.  Every report is read and checked before anything is written; each bad one gets one
line.  Caps: a report of at most 64 MB and 20000 claims, a thesis text of at most 16 MB; the site's
size is linear in the report's (links lists and graphs are bounded, every link is in ``links.json``).

Exit codes: 0 written; 2 bad usage, any bad report file (one line each, nothing written), or a folder
that is not a site; 143 on SIGTERM (the previous site kept, no temporary folder left).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from theorems.app.args import MAX_CHAPTER, MAX_SEED, claim_id, integer, not_applicable
from theorems.engine.run import MAX_JOBS

__all__ = ["add_arguments", "main", "figure_entries"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = (
        "Exit status: 0 written, 2 bad usage or a bad report (one line each; nothing written), 143 interrupted. "
        "Caps: reports of at most 64 MB and 20000 claims; --jobs 1.." + str(MAX_JOBS) + "."
    )
    p.add_argument(
        "reports", nargs="*", metavar="REPORT.json", help="ltf verify --format json reports (first: primary)"
    )
    p.add_argument("--html", metavar="DIR", required=True, help="the folder to write the site into")
    p.add_argument("--thesis", metavar="FILE", help="the thesis text (default: ../shared/thesis/... or $LTF_SHARED)")
    p.add_argument("--figures", action="store_true", help="draw the reproducible figures into the site")
    p.add_argument("--no-witnesses", action="store_true", help="do not copy the witness files into the site")
    p.add_argument(
        "--witness-dir",
        metavar="DIR",
        help="the witness folder: where ltf verify wrote (with REPORT files) or writes (without) the witnesses; "
        "only files of this folder, by name, are copied into the site (default: witnesses)",
    )
    g = p.add_argument_group("without a report: run ltf verify first (these do not apply to REPORT files)")
    g.add_argument("--budget", choices=("quick", "standard", "deep"), help="as ltf verify (default: standard)")
    g.add_argument(
        "--chapter", type=integer(1, MAX_CHAPTER, what="a chapter"), help="only chapter N (and the claims it uses)"
    )
    g.add_argument(
        "--claim", action="append", type=claim_id, metavar="ID", help="only this claim (repeatable; with what it uses)"
    )
    g.add_argument("--seed", type=integer(0, MAX_SEED, what="a seed"), help="as ltf verify (default 0)")
    g.add_argument(
        "--jobs",
        type=integer(1, MAX_JOBS, what="a number of worker processes"),
        metavar="N",
        help=f"worker processes (as ltf verify; at most {MAX_JOBS})",
    )


def figure_entries(
    registry: Any,
    *,
    draw_into: Path | None = None,
    seed: int = 0,
    horizon: int | None = None,
    only: Iterable[str] | None = None,
) -> list[Any]:
    """The figures page's entries from :data:`theorems.app.figures.FIGURES`: captions, scenarios,
    derived variants and the claims measured on each (found from the code); ``draw_into`` draws the
    available ones there (``only`` those named; ``horizon``: shorter runs than the scenarios', said
    under each image)."""
    from theorems.app.figures import FIGURES, claims_on
    from theorems.app.site import FigureEntry

    out = []
    for fig in FIGURES.values():
        scenarios = []
        for name in fig.scenarios:
            drawn = fig.configurations(name)
            scenarios.append((name, tuple(fig.scenarios[name]), tuple((k, why) for k, why in drawn if why)))
        image, note = None, ""
        if draw_into is not None and fig.available and (only is None or fig.name in set(only)):
            path = draw_into / f"figure-{fig.name}.png"
            print(f"ltf report: drawing {fig.title} ...", file=sys.stderr)
            try:
                image = str(fig.build(path, seed=seed, horizon=horizon))
                span = "the scenario's full horizon" if horizon is None else f"horizon shortened to {horizon} samples"
                note = f"ltf reproduce {fig.name} --seed {seed}: {span}"
            except Exception as exc:  # a figure that cannot be drawn here is said so on the page, not fatal
                note = f"could not be drawn: {type(exc).__name__}: {exc}"
        out.append(
            FigureEntry(
                fig.name,
                fig.title,
                fig.anchor,
                fig.chapter,
                fig.section,
                " ".join(fig.caption.split()),
                fig.pending,
                tuple(scenarios),
                tuple(claims_on(fig, registry)),
                image,
                note,
            )
        )
    return out


def _run_verify(args: argparse.Namespace) -> dict[str, Any]:
    from theorems.app.cmd_verify import default_jobs
    from theorems.app.site import ReportError
    from theorems.engine.claims import load_all
    from theorems.engine.report import to_json
    from theorems.engine.run import run_claims

    reg = load_all()
    try:
        claims = reg.select(chapter=args.chapter, ids=args.claim)
    except KeyError as exc:
        raise ReportError(f"--claim: {exc.args[0]}") from None
    if not claims:
        raise ReportError(f"--chapter {args.chapter}: no claims")
    requested = {c.id for c in reg.select(chapter=args.chapter, ids=args.claim, closure=False)}
    budget = args.budget or "standard"
    print(f"ltf report: running ltf verify on {len(claims)} claims at the {budget} budget ...", file=sys.stderr)
    rep = run_claims(
        claims,
        budget=budget,
        seed=args.seed or 0,
        witness_dir=args.witness_dir or "witnesses",
        requested=requested,
        jobs=args.jobs or default_jobs(),
    )
    return to_json(rep)


def _load_all(paths: list[str]) -> list[dict[str, Any]] | None:
    """Every report read and checked; each bad one is one line on standard error (None if any: then
    nothing is written)."""
    from theorems.app.site import ReportError, load_report

    out, bad = [], 0
    for p in paths:
        try:
            out.append(load_report(p))
        except ReportError as exc:
            print(f"ltf report: error: {exc}", file=sys.stderr)
            bad += 1
    return None if bad else out


def main(args: argparse.Namespace) -> int:
    from oracles.outputs import temporary_folder
    from theorems.app.site import ReportError, SiteError, ThesisText, build_site, thesis_path
    from theorems.app.site.build import check_target
    from theorems.engine.claims import load_all

    try:
        if args.reports:
            not_applicable(args, ["budget", "chapter", "claim", "seed", "jobs"], "to REPORT files (only to a run)")
        if args.no_witnesses and args.reports:
            not_applicable(args, ["witness_dir"], "with --no-witnesses and REPORT files")
        check_target(Path(args.html))
        tpath = Path(args.thesis) if args.thesis else thesis_path()
        if args.reports:
            reports = _load_all(args.reports)
            if reports is None:
                return 2
            names = [Path(p).name for p in args.reports]
        else:
            reports = [_run_verify(args)]
            names = [
                f"ltf verify --budget {args.budget or 'standard'}"
                + (f" --chapter {args.chapter}" if args.chapter else "")
                + "".join(f" --claim {i}" for i in args.claim or ())
            ]
        thesis, note = None, ""
        try:
            thesis = ThesisText.from_file(tpath)
        except (OSError, ValueError) as exc:
            if args.thesis:
                raise ReportError(f"--thesis {tpath}: {getattr(exc, 'strerror', None) or exc}") from None
            note = f"The thesis text was not found at {tpath} (set LTF_SHARED or --thesis): no passage is shown."
            print(f"ltf report: {note}", file=sys.stderr)
        with temporary_folder(prefix="ltf-figures-") as tmp:
            entries = figure_entries(load_all(), draw_into=tmp if args.figures else None)
            res = build_site(
                reports,
                args.html,
                names=names,
                thesis=thesis,
                thesis_note=note,
                figures=entries,
                witness_dir=None if args.no_witnesses else Path(args.witness_dir or "witnesses"),
            )
    except (ReportError, SiteError, ValueError) as exc:
        print(f"ltf report: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    items = list(res.graphs.items())
    graphs = ", ".join(f"chapter {ch}: {n} nodes, {e} edges" for ch, (n, e) in items[:12])
    if len(items) > 12:
        graphs += f", and {len(items) - 12} more chapters"
    print(
        f"ltf report: {res.claims} claim pages ({res.located} with their thesis passage), {res.pages} pages in all, "
        f"{res.witnesses} witness files copied; graphs: {graphs} -> {res.path / 'index.html'}"
    )
    return 0
