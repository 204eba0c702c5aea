"""``ltf verify``: check the thesis's claims and report computed verdicts with evidence.

The checks run in worker processes (``--jobs``, default: the machine's cores, at most
:data:`theorems.engine.run.MAX_JOBS`) or on a Dask cluster (``--scheduler``); this process only
coordinates, so an interrupt (SIGINT, SIGTERM) stops the run at once: the workers are terminated,
nothing is written (an existing report and the witness folder are left as they were) and the exit
status is 130 (SIGINT) or 143 (SIGTERM).  ``--out`` and ``--witness-dir`` are checked before the run
(:mod:`oracles.outputs`: a device or FIFO such as ``/dev/null`` is written through, a symlink is
followed, a folder or a socket is refused); the report, the witnesses and the manifest are written as
one unit, so a failed write (a full disk) keeps the previous report with its witnesses.

Exit status: 0 written (and no verdict of ``--fail-on`` met), 1 a verdict of ``--fail-on`` met, 2 bad
usage or an output that cannot be written (one line), 130/143 interrupted.
"""

from __future__ import annotations

import argparse
import os
import sys

from theorems.app.args import MAX_CHAPTER, MAX_SEED, claim_id, integer, not_applicable
from theorems.engine.evidence import VERDICTS
from theorems.engine.run import MAX_JOBS

__all__ = ["add_arguments", "main"]

FAIL_ON = (*VERDICTS, "proof-gap", "finding")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = (
        "Exit status: 0 written, 1 a --fail-on verdict met, 2 bad usage or an output that cannot be written "
        "(one line), 130/143 interrupted (nothing written). Caps: --jobs 1.." + str(MAX_JOBS) + ", --seed 0..2^63-1."
    )
    p.add_argument(
        "--chapter",
        type=integer(1, MAX_CHAPTER, what="a chapter"),
        help="only the claims of chapter N (and the claims they use)",
    )
    p.add_argument(
        "--claim", action="append", type=claim_id, metavar="ID", help="only this claim (repeatable; with what it uses)"
    )
    p.add_argument("--budget", choices=("quick", "standard", "deep"), default="standard", help="how hard to check")
    p.add_argument(
        "--seed", type=integer(0, MAX_SEED, what="a seed"), default=0, help="seed of every random choice (default 0)"
    )
    p.add_argument("--format", choices=("table", "md", "json", "junit"), default="table")
    p.add_argument(
        "--out",
        metavar="PATH",
        help="write the report here instead of standard output (a device or FIFO is written through, a symlink "
        "followed; never renamed over)",
    )
    p.add_argument("--witness-dir", metavar="DIR", default="witnesses", help="where refutation witnesses go")
    p.add_argument(
        "--jobs",
        type=integer(1, MAX_JOBS, what="a number of worker processes"),
        metavar="N",
        help=f"worker processes (default: the machine's cores; at most {MAX_JOBS}); the report does not depend on it",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the claims on the Dask distributed cluster at ADDRESS (tcp://host:port; extra 'distributed'; "
        "excludes --jobs)",
    )
    p.add_argument(
        "--profile",
        action="store_true",
        help="print the slowest claims and the time per evidence method (the JSON report always has them)",
    )
    p.add_argument(
        "--fail-on",
        metavar="VERDICTS",
        default="",
        help="comma-separated headline verdicts of the thesis's claims (labelled variants excluded) that make the exit "
        f"status 1 (of {', '.join(FAIL_ON)}; 'finding': any claim refuted, unjustified or ill-formed as printed)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def default_jobs() -> int:
    """The machine's cores, within :data:`~theorems.engine.run.MAX_JOBS`."""
    return max(1, min(os.cpu_count() or 1, MAX_JOBS))


def _fail_set(text: str) -> set[str]:
    out = {s.strip() for s in text.split(",") if s.strip()}
    bad = out - set(FAIL_ON)
    if bad:
        raise ValueError(f"--fail-on: unknown verdicts {sorted(bad)} (choose from {', '.join(FAIL_ON)})")
    return out


def main(args: argparse.Namespace) -> int:
    from oracles.outputs import OutputError, OutputSet, Terminated, check_folder, check_output
    from theorems.engine.claims import load_all
    from theorems.engine.report import profile_text, render
    from theorems.engine.run import run_claims

    try:
        fail_on = _fail_set(args.fail_on)
        if args.scheduler:
            not_applicable(args, ["jobs"], "with --scheduler (the cluster's workers run the claims)")
        if args.out:
            check_output(args.out, what="--out")
        if args.witness_dir:
            wd = check_folder(args.witness_dir, what="--witness-dir")
            check_output(wd / "manifest.json", what="--witness-dir: the manifest", follow_symlinks=False)
    except ValueError as exc:
        print(f"ltf verify: {exc}", file=sys.stderr)
        return 2
    reg = load_all()
    try:
        claims = reg.select(chapter=args.chapter, ids=args.claim)
    except KeyError as exc:
        print(f"ltf verify: {exc.args[0]}", file=sys.stderr)
        return 2
    if not claims:
        print("ltf verify: no claims selected", file=sys.stderr)
        return 2
    requested = {c.id for c in reg.select(chapter=args.chapter, ids=args.claim, closure=False)}
    outputs = OutputSet()
    kw = dict(
        budget=args.budget,
        seed=args.seed,
        witness_dir=args.witness_dir,
        requested=requested,
        jobs=args.jobs or default_jobs(),
        scheduler=args.scheduler,
        outputs=outputs,
    )
    try:
        with outputs:
            show = not args.no_progress and sys.stderr.isatty()
            if show:
                from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

                with Progress(
                    TextColumn("[bold]ltf verify"),
                    BarColumn(),
                    MofNCompleteColumn(),
                    TimeElapsedColumn(),
                    TextColumn("{task.description}"),
                    transient=True,
                ) as bar:
                    task = bar.add_task("", total=len(claims))

                    def progress(c, r):
                        bar.update(task, description=c.id)
                        if r is not None:
                            bar.advance(task)

                    rep = run_claims(claims, progress=progress, **kw)
            else:
                rep = run_claims(claims, **kw)
            text = render(rep, args.format)
            if args.out:
                outputs.stage(args.out, text, what="--out")
            outputs.commit()  # the report, the witnesses and the manifest together
        if args.out:
            counts = ", ".join(f"{v}: {n}" for v, n in sorted(rep.by_verdict().items()))
            var = rep.by_verdict(variants=True)
            extra = f"; variants: {', '.join(f'{v}: {n}' for v, n in sorted(var.items()))}" if var else ""
            print(
                f"ltf verify: {len(rep.results)} claims ({counts}{extra}) in {rep.elapsed:.1f} s -> {args.out}",
                file=sys.stderr,
            )
        else:
            sys.stdout.write(text)
        if args.profile:
            print(profile_text(rep), file=sys.stderr)
    except (Terminated, KeyboardInterrupt) as exc:
        import signal

        signum = exc.signum if isinstance(exc, Terminated) else signal.SIGINT
        name = signal.Signals(signum).name
        print(
            f"ltf verify: interrupted ({name}); no report written, "
            "the witness folder is as the last complete run left it",
            file=sys.stderr,
        )
        return 128 + int(signum)
    except OutputError as exc:
        print(f"ltf verify: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full disk: nothing was put in place
        where = f"{exc.filename}: " if exc.filename else ""
        print(
            f"ltf verify: {where}{exc.strerror or exc}; the previous report and witness folder are unchanged",
            file=sys.stderr,
        )
        return 2
    except ValueError as exc:  # a scheduler that cannot be reached, ...
        print(f"ltf verify: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    thesis = [r for r in rep.results if not r.claim.variant]
    hit = {r.verdict for r in thesis}
    if any(r.proof_gap for r in thesis):
        hit.add("proof-gap")
    if rep.findings():
        hit.add("finding")
    return 1 if hit & fail_on else 0
