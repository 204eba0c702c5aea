"""``ltf replay FILE...``: recompute witnesses in high precision.

Every file is replayed, whatever happens to the others; one line per file (on standard output for a
witness replayed, on standard error for a file that is not one).  The exit status is 2 if any file is
not a valid witness (it cannot be read -- missing, a FIFO, a folder --, breaks the grammar, is a run's
manifest rather than a witness, names no claim or relation, asks for more than the claim's largest
budget or for inputs outside the relation's domain such as a negative seed), else 1 if any refutation
does not stand (outside a hypothesis of its claim, the hypothesis named; holds; undecided; the
file's stored margin or test disagree with the recomputed ones), else 0.

Caps: a witness file of at most 4 MB, nested at most 8 levels; ``--max-prec`` 256..65536 bits.
"""

from __future__ import annotations

import argparse
import sys

from theorems.app.args import integer

__all__ = ["add_arguments", "main"]

MIN_PREC, MAX_PREC = 256, 65536


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = (
        "Exit status: 2 if any file is not a valid witness (one line each), else 1 if any refutation does not "
        "stand, else 0. Every file is replayed."
    )
    p.add_argument("file", nargs="+", help="witness file(s) written by ltf verify (not the run's manifest.json)")
    p.add_argument(
        "--max-prec",
        type=integer(MIN_PREC, MAX_PREC, what="a precision in bits"),
        default=8192,
        help=f"largest Arb precision in bits ({MIN_PREC}..{MAX_PREC}, default 8192)",
    )


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all
    from theorems.engine.witness import WitnessError, replay

    reg = load_all()
    bad = does_not_stand = 0
    for f in args.file:
        try:
            r = replay(f, reg, max_prec=args.max_prec)
        except WitnessError as exc:
            why = " ".join(str(exc).split()).removeprefix(f"{f}: ")
            print(f"{f}: invalid witness: {why}", file=sys.stderr)
            bad += 1
            continue
        print(f"{f}: {r.claim} [{r.relation}]: {' '.join(r.message.split())}")
        if not r.stands:
            does_not_stand += 1
    if bad:
        return 2
    return 1 if does_not_stand else 0
