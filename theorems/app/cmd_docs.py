"""``ltf docs``: the generated documentation of the thesis's claims (:mod:`theorems.app.docs`).

``ltf docs --out docs/thesis`` runs every claim at the quick budget (seed 0) and writes the pages;
``--report FILE`` renders a report written by ``ltf verify --format json`` instead; ``--check``
writes nothing and exits 1 when the folder's pages differ from the regeneration (0 when they
agree), naming each page that differs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_arguments", "main"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="docs/thesis", metavar="DIR", help="where the pages go (default docs/thesis)")
    p.add_argument("--report", metavar="FILE", help="render this JSON report instead of running the claims")
    p.add_argument("--budget", default="quick", choices=("quick", "standard", "deep"), help="budget of the run")
    p.add_argument("--seed", type=int, default=0, help="seed of the run (default 0)")
    p.add_argument("--jobs", type=int, default=None, metavar="N", help="worker processes of the run")
    p.add_argument("--check", action="store_true", help="compare with DIR instead of writing; exit 1 if they differ")


def pages_of(args: argparse.Namespace) -> dict[str, str]:
    from theorems.app.docs import render_docs

    if args.report:
        from theorems.app.site.model import load_report

        return render_docs(load_report(args.report))
    from theorems.engine import load_all, run_claims
    from theorems.engine.report import to_json

    rep = run_claims(list(load_all()), budget=args.budget, seed=args.seed, witness_dir=None, jobs=args.jobs)
    return render_docs(to_json(rep))


def main(args: argparse.Namespace) -> int:
    from oracles.outputs import OutputSet, check_folder

    out = Path(args.out)
    if not args.check:
        check_folder(out, what="--out")  # before the run: an unusable folder fails at once
    pages = pages_of(args)
    if args.check:
        differ = [n for n, text in sorted(pages.items()) if not (out / n).is_file() or (out / n).read_text() != text]
        extra = sorted(p.name for p in out.glob("*.md") if p.name not in pages) if out.is_dir() else []
        for n in differ:
            print(f"ltf docs: {out / n} differs from the regeneration", file=sys.stderr)
        for n in extra:
            print(f"ltf docs: {out / n} is not a generated page", file=sys.stderr)
        return 1 if differ or extra else 0
    with OutputSet() as outputs:  # every page or none
        for name, text in sorted(pages.items()):
            outputs.stage(out / name, text, what="--out")
        outputs.commit()
    print(f"ltf docs: {len(pages)} pages -> {out}")
    return 0
