"""``ltf replay FILE...``: recompute witnesses in high precision.

Every file is replayed, whatever happens to the others; one line per file.  The exit status is 0 if
every refutation stands, 1 if one does not (outside a hypothesis, holds, undecided, or the file's
stored margin or test disagree with the recomputed ones), 2 if a file is not a valid witness (it
cannot be read, breaks the grammar, names no claim or relation, or asks for more than the claim's
largest budget).
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "main"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", nargs="+", help="witness file(s) written by ltf verify")
    p.add_argument("--max-prec", type=int, default=8192, help="largest Arb precision in bits (default 8192)")


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all
    from theorems.engine.witness import WitnessError, replay

    reg = load_all()
    bad = does_not_stand = 0
    for f in args.file:
        if f.endswith("manifest.json"):
            continue  # the run's manifest sits beside its witnesses (witnesses/*.json)
        try:
            r = replay(f, reg, max_prec=args.max_prec)
        except WitnessError as exc:
            print(f"{f}: invalid witness: {exc}", file=sys.stderr)
            bad += 1
            continue
        print(f"{f}: {r.claim} [{r.relation}]: {r.message}")
        if not r.stands:
            does_not_stand += 1
    if bad:
        return 2
    return 1 if does_not_stand else 0
