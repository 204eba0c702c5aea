"""``ltf show ID``: one claim's declaration and the documentation of its check."""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "main"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    from theorems.app.args import claim_id

    p.add_argument("id", type=claim_id, help="claim id (see ltf list)")


def main(args: argparse.Namespace) -> int:
    from theorems.engine.claims import load_all

    reg = load_all()
    if args.id not in reg:
        print(f"ltf show: no claim {args.id!r}", file=sys.stderr)
        return 2
    c = reg.get(args.id)
    d = c.declaration()
    print(f"{c.id}\n  {c.ref.label}, section {c.ref.section}, chapter {c.ref.chapter}, {' '.join(c.ref.equations)}")
    print(f"  kind: {c.kind}; form: {c.form}")
    print(f"  declared at: {c.origin}")
    print(f"  statement: {c.statement}")
    if c.reading:
        print(f"  reading: {c.reading}")
    if c.uses:
        print(f"  uses: {', '.join(c.uses)}")
    if c.corrects:
        print(f"  corrects: {c.corrects}")
    if c.about:
        print(f"  about (referred to, not used): {', '.join(c.about)}")
    if c.variant:
        print(f"  labelled variant (not the thesis; never a finding): {c.variant}")
    for h in c.hypotheses:
        print(f"  hypothesis {h.name}: {h.text}")
    users = [o.id for o in reg if c.id in o.uses]
    if users:
        print(f"  used by: {', '.join(users)}")
    fixes = [o.id for o in reg if o.corrects == c.id]
    if fixes:
        print(f"  corrected by: {', '.join(fixes)}")
    for name, text in d["relations"].items():
        print(f"  relation {name}: {text}")
    if c.doc:
        print()
        print(c.doc)
    return 0
