"""``ltf list``: the registered claims (id, label, equations, kind)."""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["add_arguments", "main"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--chapter", type=int, help="only chapter N")
    p.add_argument("--format", choices=("table", "json"), default="table")


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all

    reg = load_all()
    claims = [c for c in reg if args.chapter is None or c.ref.chapter == args.chapter]
    if args.format == "json":
        sys.stdout.write(json.dumps([c.declaration() for c in claims], indent=2) + "\n")
        return 0
    for c in claims:
        extra = f"  [corrects {c.corrects}]" if c.corrects else ""
        print(f"{c.id:<48} {c.ref.label} §{c.ref.section} {' '.join(c.ref.equations)}  ({c.kind}){extra}")
    print(f"{len(claims)} claims")
    return 0
