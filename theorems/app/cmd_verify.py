"""``ltf verify``: check the thesis's claims and report computed verdicts with evidence.

The checks run in worker processes (``--jobs``, default: the machine's cores) or on a Dask cluster
(``--scheduler``); this process only coordinates, so an interrupt (SIGINT, SIGTERM) stops the run at
once: the workers are terminated, nothing is written (an existing report and the witness folder are
left as they were) and the exit status is 130 (SIGINT) or 143 (SIGTERM).  ``--out`` and
``--witness-dir`` are checked before the run; the report and the witnesses are written atomically.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from pathlib import Path

from theorems.engine.evidence import VERDICTS

__all__ = ["add_arguments", "main"]

FAIL_ON = (*VERDICTS, "proof-gap", "finding")


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, found {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, found {v}")
    return v


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--chapter", type=int, help="only the claims of chapter N (and the claims they use)")
    p.add_argument("--claim", action="append", metavar="ID", help="only this claim (repeatable; with what it uses)")
    p.add_argument("--budget", choices=("quick", "standard", "deep"), default="standard", help="how hard to check")
    p.add_argument("--seed", type=int, default=0, help="seed of every random choice (default 0)")
    p.add_argument("--format", choices=("table", "md", "json", "junit"), default="table")
    p.add_argument("--out", metavar="PATH", help="write the report here instead of standard output")
    p.add_argument("--witness-dir", metavar="DIR", default="witnesses", help="where refutation witnesses go")
    p.add_argument(
        "--jobs",
        type=_positive_int,
        default=os.cpu_count() or 1,
        metavar="N",
        help="worker processes (default: the machine's cores); the report does not depend on it",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the claims on the Dask distributed cluster at ADDRESS (tcp://host:port; extra 'distributed')",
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


def _fail_set(text: str) -> set[str]:
    out = {s.strip() for s in text.split(",") if s.strip()}
    bad = out - set(FAIL_ON)
    if bad:
        raise ValueError(f"--fail-on: unknown verdicts {sorted(bad)} (choose from {', '.join(FAIL_ON)})")
    return out


def _writable_dir(d: Path, what: str) -> None:
    """Create ``d`` if needed and prove it writable now, before the run (a temporary file)."""
    import tempfile

    try:
        d.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=d, prefix=".ltf-write-test-"):
            pass
    except OSError as exc:
        raise ValueError(f"{what} {d}: not writable ({exc.strerror or exc})") from None


class _Interrupted(BaseException):  # like KeyboardInterrupt: never caught as a check's error
    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all
    from theorems.engine.report import profile_text, render
    from theorems.engine.run import run_claims
    from theorems.engine.witness import atomic_write

    try:
        fail_on = _fail_set(args.fail_on)
        if args.out:
            out = Path(args.out)
            if out.is_dir():
                raise ValueError(f"--out {out}: is a directory")
            _writable_dir(out.parent if str(out.parent) else Path("."), "--out folder")
        if args.witness_dir:
            _writable_dir(Path(args.witness_dir), "--witness-dir")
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

    def on_signal(signum: int, frame: object) -> None:
        raise _Interrupted(signum)

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    kw = dict(
        budget=args.budget,
        seed=args.seed,
        witness_dir=args.witness_dir,
        requested=requested,
        jobs=args.jobs,
        scheduler=args.scheduler,
    )
    try:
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
                    if r is None:
                        bar.update(task, description=c.id)
                    else:
                        bar.update(task, description=c.id)
                        bar.advance(task)

                rep = run_claims(claims, progress=progress, **kw)
        else:
            rep = run_claims(claims, **kw)
        text = render(rep, args.format)
        if args.out:
            try:
                atomic_write(args.out, text)  # the old report stays whole if this fails
            except OSError as exc:
                print(
                    f"ltf verify: --out {args.out}: {exc.strerror or exc}; the previous file is unchanged",
                    file=sys.stderr,
                )
                return 2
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
    except (_Interrupted, KeyboardInterrupt) as exc:
        signum = exc.signum if isinstance(exc, _Interrupted) else signal.SIGINT
        name = signal.Signals(signum).name
        print(
            f"ltf verify: interrupted ({name}); no report written, "
            "the witness folder is as the last complete run left it",
            file=sys.stderr,
        )
        return 128 + int(signum)
    except (ValueError, OSError) as exc:  # a scheduler that cannot be reached, a full disk, ...
        print(f"ltf verify: {exc}", file=sys.stderr)
        return 2
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
    thesis = [r for r in rep.results if not r.claim.variant]
    hit = {r.verdict for r in thesis}
    if any(r.proof_gap for r in thesis):
        hit.add("proof-gap")
    if rep.findings():
        hit.add("finding")
    return 1 if hit & fail_on else 0
