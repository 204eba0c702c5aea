"""``ltf replay FILE``: recompute a witness in high precision; exit 0 iff the refutation stands."""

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
    status = 0
    for f in args.file:
        try:
            r = replay(f, reg, max_prec=args.max_prec)
        except WitnessError as exc:
            print(f"{f}: invalid witness: {exc}", file=sys.stderr)
            status = 1
            continue
        print(f"{f}: {r.claim} [{r.relation}]: {r.message}")
        if not r.stands:
            status = 1
    return status
