"""``ltf verify``: check the thesis's claims and report computed verdicts with evidence."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from theorems.engine.evidence import VERDICTS

__all__ = ["add_arguments", "main"]

FAIL_ON = (*VERDICTS, "proof-gap", "finding")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--chapter", type=int, help="only the claims of chapter N (and the claims they use)")
    p.add_argument("--claim", action="append", metavar="ID", help="only this claim (repeatable; with what it uses)")
    p.add_argument("--budget", choices=("quick", "standard", "deep"), default="standard", help="how hard to check")
    p.add_argument("--seed", type=int, default=0, help="seed of every random choice (default 0)")
    p.add_argument("--format", choices=("table", "md", "json", "junit"), default="table")
    p.add_argument("--out", metavar="PATH", help="write the report here instead of standard output")
    p.add_argument("--witness-dir", metavar="DIR", default="witnesses", help="where refutation witnesses go")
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
        raise SystemExit(f"ltf verify: --fail-on: unknown verdicts {sorted(bad)} (choose from {', '.join(FAIL_ON)})")
    return out


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all
    from theorems.engine.report import render
    from theorems.engine.run import run_claims

    fail_on = _fail_set(args.fail_on)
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
                    bar.advance(task)

            rep = run_claims(
                claims,
                budget=args.budget,
                seed=args.seed,
                witness_dir=args.witness_dir,
                requested=requested,
                progress=progress,
            )
    else:
        rep = run_claims(claims, budget=args.budget, seed=args.seed, witness_dir=args.witness_dir, requested=requested)
    text = render(rep, args.format)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text, encoding="utf-8")
        counts = ", ".join(f"{v}: {n}" for v, n in sorted(rep.by_verdict().items()))
        var = rep.by_verdict(variants=True)
        extra = f"; variants: {', '.join(f'{v}: {n}' for v, n in sorted(var.items()))}" if var else ""
        print(
            f"ltf verify: {len(rep.results)} claims ({counts}{extra}) in {rep.elapsed:.1f} s -> {args.out}",
            file=sys.stderr,
        )
    else:
        sys.stdout.write(text)
    thesis = [r for r in rep.results if not r.claim.variant]
    hit = {r.verdict for r in thesis}
    if any(r.proof_gap for r in thesis):
        hit.add("proof-gap")
    if rep.findings():
        hit.add("finding")
    return 1 if hit & fail_on else 0
