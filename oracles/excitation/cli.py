"""``ltf excitation``: check, generate, decide and transform chapter-7 certificate files.

::

    ltf excitation check FILE...                      # exit 0 iff every has/lacks entry is established,
                                                      # 1 if one is not (named), 2 for a malformed file
    ltf excitation generate --has GPE-2 --lacks WPE --n 2 --seed 3 --param decay=3/2 --out f.json [--plot f.png]
    ltf excitation decide SPEC.json --out f.json      # classify your own family (or prefix: evidence)
    ltf excitation construct theorem12 f.json --out g.json   # theorem12, corollary4, proposition7
    ltf excitation pairs [--n N]                      # the separable pairs of the hierarchy

Bad input gets one line naming the file and the field, and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from oracles.excitation import definitions as D
from oracles.files import MAX_BYTES, CaseFormatError, read_json

__all__ = ["add_arguments", "main"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``ltf excitation``."""
    sub = parser.add_subparsers(dest="excitation_command", metavar="ACTION")
    c = sub.add_parser("check", help="check certificate files (ltf-excitation/1); exit 0/1/2")
    c.add_argument("files", nargs="+", type=Path)
    c.add_argument("--format", choices=("table", "json"), default="table")
    c.add_argument("--verbose", "-v", action="store_true", help="print each certificate's argument")
    c.add_argument("--max-bytes", type=int, default=MAX_BYTES)
    g = sub.add_parser("generate", help="write a certified sequence that has A and lacks B")
    g.add_argument("--has", action="append", default=[], metavar="CLASS", help=f"one of {', '.join(D.CLASSES)}")
    g.add_argument("--lacks", action="append", default=[], metavar="CLASS")
    g.add_argument("--n", type=int, default=1, help="dimension (default 1)")
    g.add_argument("--seed", type=int, default=0)
    g.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="family, decay, growth, repeat, ratio, period, support, rotation, steps (oracles.excitation.generator)",
    )
    g.add_argument("--out", type=Path, required=True)
    g.add_argument("--plot", type=Path, default=None, metavar="FILE.png")
    g.add_argument("--steps", type=int, default=48, help="steps of the RLS consequence (default 48)")
    d = sub.add_parser("decide", help="classify a sequence spec (family: certificates; prefix: evidence)")
    d.add_argument("spec", type=Path, help="a sequence spec (JSON) or a certificate file")
    d.add_argument("--out", type=Path, required=True)
    d.add_argument("--plot", type=Path, default=None)
    d.add_argument("--steps", type=int, default=48)
    d.add_argument("--max-bytes", type=int, default=MAX_BYTES)
    t = sub.add_parser("construct", help="apply a construction of the chapter's proofs to a file's certificates")
    t.add_argument("construction", choices=("theorem12", "corollary4", "proposition7", "theorem11"))
    t.add_argument("file", type=Path)
    t.add_argument("--out", type=Path, required=True)
    t.add_argument("--max-bytes", type=int, default=MAX_BYTES)
    p = sub.add_parser("pairs", help="list the pairs (A, B) with A not implying B")
    p.add_argument("--n", type=int, default=1)


def _err(msg: str) -> int:
    print(f"ltf excitation: {msg}", file=sys.stderr)
    return 2


def _classes(values: list[str]) -> list[str]:
    out: list[str] = []
    for v in values:
        out += [c.strip() for c in v.split(",") if c.strip()]
    return out


def _params(values: list[str]) -> dict[str, str]:
    out = {}
    for v in values:
        if "=" not in v:
            raise ValueError(f"--param {v!r}: expected KEY=VALUE")
        k, _, val = v.partition("=")
        out[k.strip()] = val.strip()
    return out


def main(args: argparse.Namespace) -> int:
    cmd = getattr(args, "excitation_command", None)
    if cmd == "check":
        return _check(args)
    if cmd == "generate":
        return _generate(args)
    if cmd == "decide":
        return _decide(args)
    if cmd == "construct":
        return _construct(args)
    if cmd == "pairs":
        from oracles.excitation.generator import separable_pairs

        for a, b in separable_pairs(args.n):
            print(f"--has {a} --lacks {b}")
        return 0
    return _err("expected an action: check, generate, decide, construct or pairs")


def _check(args: argparse.Namespace) -> int:
    from oracles.excitation.certificates import check_file

    worst = 0
    reports = []
    for f in args.files:
        rep = check_file(f, max_bytes=args.max_bytes)
        reports.append(rep)
        worst = max(worst, rep.exit_code)
        if args.format == "table":
            if rep.malformed is not None:
                print(f"ltf excitation: {rep.malformed}", file=sys.stderr)
            else:
                print(rep.text(verbose=args.verbose))
    if args.format == "json":
        print(json.dumps([r.to_json() for r in reports], indent=1))
    return worst


def _finish(doc: dict[str, Any], out: Path, plot: Path | None) -> int:
    from oracles.excitation.certificates import check_document, write_document

    rep = check_document(json.loads(json.dumps(doc)), str(out))
    write_document(out, doc)
    print(rep.text())
    if plot is not None:
        from oracles.excitation.plot import plot_document

        plot_document(doc, plot)
        print(f"window diagram: {plot}")
    return rep.exit_code


def _generate(args: argparse.Namespace) -> int:
    from oracles.excitation.generator import GenerationError, generate

    try:
        g = generate(
            _classes(args.has),
            _classes(args.lacks),
            n=args.n,
            seed=args.seed,
            params=_params(args.param),
            steps=args.steps,
        )
    except (GenerationError, ValueError) as exc:
        return _err(str(exc))
    return _finish(g.document, args.out, args.plot)


def _load_sequence(path: Path, max_bytes: int) -> Any:
    from oracles.excitation.sequences import from_json

    obj = read_json(path, max_bytes)
    if isinstance(obj, dict) and "schema" in obj:
        obj = obj.get("sequence")
    return from_json(obj, f"{path}: sequence")


def _decide(args: argparse.Namespace) -> int:
    from oracles.excitation.certificates import document
    from oracles.excitation.deciders import decide
    from oracles.excitation.prefix_evidence import evidence
    from oracles.excitation.rls_consequence import consequence
    from oracles.excitation.sequences import Family

    try:
        seq = _load_sequence(args.spec, args.max_bytes)
    except CaseFormatError as exc:
        return _err(str(exc))
    try:
        if isinstance(seq, Family):
            dec = decide(seq)
            extra = {"consequence": consequence(seq, dec.certificates, K=args.steps)}
            doc = document(seq, dec.certificates, undecided=dec.undecided, extra=extra)
            return _finish(doc, args.out, args.plot)
        doc = document(seq, {}, has=[], lacks=[], extra={"evidence": evidence(seq)})
    except (ArithmeticError, ValueError) as exc:
        return _err(f"{args.spec}: evaluating the sequence failed: {exc}")
    return _finish(doc, args.out, None)


def _construct(args: argparse.Namespace) -> int:
    from oracles.excitation import constructions as C
    from oracles.excitation.certificates import document, read_document

    try:
        obj = read_json(args.file, args.max_bytes)
        seq, has, lacks, certs = read_document(obj, str(args.file))
    except CaseFormatError as exc:
        return _err(str(exc))
    from oracles.excitation.sequences import Family

    if not isinstance(seq, Family):
        from oracles.excitation.prefix_evidence import evidence

        if args.construction != "theorem11":
            return _err(f"{args.file}: on a prefix only theorem11 (windows (7.16)) applies")
        doc = document(seq, {}, has=[], lacks=[], extra={"evidence": evidence(seq)})
        return _finish(doc, args.out, None)
    new = dict(certs)
    try:
        if args.construction in ("theorem12", "corollary4"):
            w = certs.get("WPE")
            if w is None or not w.holds:
                return _err(f"{args.file}: no WPE certificate to transform")
            if args.construction == "theorem12":
                new["MEOP"] = C.theorem12(w)
                if seq.n == 1:
                    new["OP"] = C.theorem12(w, cls="OP")
            else:
                new["WPE"] = C.corollary4(w)
        elif args.construction == "proposition7":
            pe = certs.get("PE")
            if pe is not None and pe.holds:
                new["MEOP"] = C.pe_to_meop(pe)
            m = certs.get("MEOP")
            if m is not None and m.holds and m.method == "bip" and m.data.get("bip", {}).get("kind") == "uniform":
                new["PE"] = C.meop_to_pe(m)
            if new == certs:
                return _err(f"{args.file}: no PE certificate and no MEOP of constant-length windows")
        else:
            from oracles.excitation.prefix_evidence import evidence

            doc = document(seq, certs, has=has, lacks=lacks, extra={"evidence": evidence(seq)})
            return _finish(doc, args.out, None)
    except ValueError as exc:
        return _err(f"{args.file}: {exc}")
    doc = document(seq, new, has=has, lacks=lacks)
    return _finish(doc, args.out, None)
