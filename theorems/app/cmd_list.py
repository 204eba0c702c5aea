"""``ltf list``: the registered claims (id, label, equations, kind, where each is declared)."""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["add_arguments", "main"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    from theorems.app.args import MAX_CHAPTER, integer

    p.add_argument("--chapter", type=integer(1, MAX_CHAPTER, what="a chapter"), help="only chapter N")
    p.add_argument(
        "--format",
        choices=("table", "json"),
        default="table",
        help="json: an array of objects with id, chapter, section, label, equations, kind, form, uses, "
        "corrects and origin (path:line of the declaration, relative to the repository root)",
    )


def entry(c: object) -> dict:
    """One claim of ``ltf list --format json``."""
    d = c.declaration()  # type: ignore[attr-defined]
    return {
        "id": d["id"],
        "chapter": d["ref"]["chapter"],
        "section": d["ref"]["section"],
        "label": d["ref"]["label"],
        "equations": d["ref"]["equations"],
        "kind": d["kind"],
        "form": d["form"],
        "uses": d["uses"],
        "corrects": d["corrects"],
        "origin": d["origin"],
    }


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all

    reg = load_all()
    claims = [c for c in reg if args.chapter is None or c.ref.chapter == args.chapter]
    try:
        if args.format == "json":
            sys.stdout.write(json.dumps([entry(c) for c in claims], indent=2) + "\n")
            return 0
        for c in claims:
            extra = f"  [corrects {c.corrects}]" if c.corrects else ""
            print(f"{c.id:<48} {c.ref.label} §{c.ref.section} {' '.join(c.ref.equations)}  ({c.kind}){extra}")
        print(f"{len(claims)} claims")
    except BrokenPipeError:  # `ltf list | head`
        sys.stderr.close()
    return 0
