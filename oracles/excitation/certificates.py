"""Certificate files (schema ``ltf-excitation/1``) and the independent checker.

A file states which classes of chapter 7 a sequence has and lacks, each with a certificate::

    {
      "schema": "ltf-excitation/1",
      "sequence": {"type": "family", "n": 1, "terms": [...]},   # or {"type": "prefix", ...}
      "has":   ["WPE", "MEOP", "OP", "7.15", "GPE-2", "GPE-1"],
      "lacks": ["PE"],
      "certificates": {"WPE": {"class": "WPE", "holds": true, "method": "bip",
                               "trust": ["arb", "exact-period", "symbolic"], "data": {...}}, ...},
      "undecided":   {"...": "reason"},          # optional, informational
      "consequence": {...},                       # optional: the RLS consequence, checked
      "evidence":    [...],                       # optional: prefix evidence, checked, never a proof
      "generator":   {...}, "notes": "..."        # optional, informational
    }

Class names: ``PE``, ``GPE-1``, ``GPE-2``, ``WPE``, ``MEOP``, ``OP``, ``7.15`` (see
:mod:`oracles.excitation.definitions`).  Each entry of ``has`` (``lacks``) needs a certificate
under its class name with ``holds`` true (false); the methods and their data are documented in
:mod:`oracles.excitation.kernel`.

:func:`check_file` is the checker behind ``ltf excitation check FILE``: it reads the file strictly
(:func:`oracles.files.read_json`), rebuilds the sequence from its spec, and lets the
:class:`~oracles.excitation.kernel.Kernel` re-derive every certificate from the sequence alone --
it never runs the deciders' search.  Exit status: 0 iff every entry of ``has`` and ``lacks`` (and
the checked ``consequence`` and ``evidence`` sections) is established, 1 if any is not (each is
named with the reason), 2 for a malformed file (one line naming the file and the field).  A
prefix establishes no class: a ``has``/``lacks`` entry on a prefix is reported as not established
("evidence on a prefix is not a proof").
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from oracles.excitation import definitions as D
from oracles.excitation.kernel import Certificate, Entry, Kernel, Verdict
from oracles.excitation.prefix_evidence import verify_records
from oracles.excitation.sequences import ExcitationFormatError, Family, Prefix, from_json
from oracles.files import MAX_BYTES, CaseFormatError, read_json

__all__ = [
    "SCHEMA",
    "Entry",
    "CheckReport",
    "check_document",
    "check_file",
    "read_document",
    "write_document",
    "document",
]

SCHEMA = "ltf-excitation/1"
_KEYS = {
    "schema",
    "sequence",
    "has",
    "lacks",
    "certificates",
    "undecided",
    "consequence",
    "evidence",
    "generator",
    "notes",
}


@dataclass
class CheckReport:
    """What :func:`check_document` found; :attr:`exit_code` is the CLI's status."""

    path: str
    entries: list[Entry] = field(default_factory=list)
    malformed: str | None = None
    sequence: str = ""

    @property
    def exit_code(self) -> int:
        if self.malformed is not None:
            return 2
        return 0 if all(e.ok for e in self.entries) else 1

    @property
    def failures(self) -> list[Entry]:
        return [e for e in self.entries if not e.ok]

    def text(self, *, verbose: bool = False) -> str:
        if self.malformed is not None:
            return f"{self.malformed}"
        lines = [f"{self.path}: {self.sequence}"]
        for e in self.entries:
            lines.append(e.line())
            if verbose:
                lines += [f"        {d}" for d in e.details]
        n_ok = sum(e.ok for e in self.entries)
        lines.append(f"{n_ok} of {len(self.entries)} entries established; exit {self.exit_code}")
        return "\n".join(lines)

    def to_json(self) -> dict[str, Any]:
        return {
            "file": self.path,
            "exit": self.exit_code,
            "malformed": self.malformed,
            "sequence": self.sequence,
            "entries": [
                {
                    "side": e.side,
                    "class": e.cls,
                    "established": e.ok,
                    "reason": e.reason,
                    "trust": list(e.trust),
                    "details": e.details,
                }
                for e in self.entries
            ],
        }


def _class_list(v: Any, path: str) -> list[str]:
    if not isinstance(v, list) or any(not isinstance(c, str) for c in v):
        raise ExcitationFormatError(path, "expected a list of class names")
    bad = [c for c in v if c not in D.CLASSES]
    if bad:
        raise ExcitationFormatError(path, f"unknown class {bad[0]!r} (one of {', '.join(D.CLASSES)})")
    if len(set(v)) != len(v):
        raise ExcitationFormatError(path, "a class is listed twice")
    return list(v)


def read_document(obj: Any, path: str = "file") -> tuple[Family | Prefix, list[str], list[str], dict[str, Certificate]]:
    """Parse (strictly) a document: the sequence, ``has``, ``lacks`` and the certificates."""
    if not isinstance(obj, dict):
        raise ExcitationFormatError(path, "expected an object")
    extra = set(obj) - _KEYS
    if extra:
        raise ExcitationFormatError(path, f"unknown field(s) {', '.join(sorted(extra))}")
    if obj.get("schema") != SCHEMA:
        raise ExcitationFormatError(f"{path}: schema", f"expected {SCHEMA!r}, found {obj.get('schema')!r}")
    if "sequence" not in obj:
        raise ExcitationFormatError(f"{path}: sequence", "missing")
    seq = from_json(obj["sequence"], f"{path}: sequence")
    has = _class_list(obj.get("has", []), f"{path}: has")
    lacks = _class_list(obj.get("lacks", []), f"{path}: lacks")
    cv = obj.get("certificates", {})
    if not isinstance(cv, dict):
        raise ExcitationFormatError(f"{path}: certificates", "expected an object keyed by class name")
    certs = {}
    for cls, c in cv.items():
        if cls not in D.CLASSES:
            raise ExcitationFormatError(f"{path}: certificates", f"unknown class {cls!r}")
        cert = Certificate.from_json(c, f"{path}: certificates.{cls}")
        if cert.cls != cls:
            raise ExcitationFormatError(f"{path}: certificates.{cls}.class", f"the certificate is for {cert.cls}")
        certs[cls] = cert
    und = obj.get("undecided", {})
    if not isinstance(und, dict) or any(not isinstance(v, str) for v in und.values()):
        raise ExcitationFormatError(f"{path}: undecided", "expected an object of reasons")
    return seq, has, lacks, certs


def check_document(obj: Any, path: str = "file") -> CheckReport:
    """Check every ``has``/``lacks`` entry (and the ``consequence``/``evidence`` sections) of a
    parsed document; never raises for bad content (a malformed document gives ``exit_code`` 2)."""
    rep = CheckReport(path)
    try:
        seq, has, lacks, certs = read_document(obj, path)
        rep.sequence = seq.describe()
        if isinstance(seq, Prefix):
            _check_prefix(rep, seq, has, lacks, obj, path)
            return rep
        kernel = Kernel(seq, {(c.cls, c.holds): c for c in certs.values()})
        for side, names in (("has", has), ("lacks", lacks)):
            for cls in names:
                rep.entries.append(_entry(kernel, side, cls, certs, has, lacks, seq))
        if "consequence" in obj:
            from oracles.excitation.rls_consequence import verify_consequence

            try:
                ok, reason, details = verify_consequence(seq, obj["consequence"], kernel, f"{path}: consequence")
            except ExcitationFormatError:
                raise
            except (ArithmeticError, ValueError) as exc:
                ok, reason, details = False, f"evaluating the sequence failed: {exc}", []
            rep.entries.append(Entry("check", "consequence", ok, reason, (), details))
        if "evidence" in obj:
            for e in verify_records(seq, obj["evidence"], f"{path}: evidence"):
                rep.entries.append(e)
    except ExcitationFormatError as exc:
        rep.malformed = str(exc) if str(exc).startswith(path) else f"{path}: {exc}"
    except CaseFormatError as exc:  # pragma: no cover - read_json errors come through check_file
        rep.malformed = str(exc)
    return rep


def _entry(
    kernel: Kernel, side: str, cls: str, certs: dict[str, Certificate], has: list[str], lacks: list[str], seq: Family
) -> Entry:
    if cls in has and cls in lacks:
        return Entry(side, cls, False, f"{cls} is listed in both has and lacks")
    if not D.applicable(cls, seq.n):
        return Entry(side, cls, False, f"{cls} (Definition 11) is defined for scalar sequences only; here n = {seq.n}")
    cert = certs.get(cls)
    if cert is None:
        return Entry(side, cls, False, "no certificate for this entry")
    want = side == "has"
    if cert.holds != want:
        what = "a proof" if want else "a refutation"
        got = "a proof" if cert.holds else "a refutation"
        return Entry(side, cls, False, f"the certificate is {got}; '{side}' needs {what}")
    v: Verdict = kernel.verify(cert, f"certificates.{cls}")
    return Entry(side, cls, v.ok, v.reason, tuple(sorted(v.trust)), v.details)


def _check_prefix(
    rep: CheckReport, seq: Prefix, has: list[str], lacks: list[str], obj: dict[str, Any], path: str
) -> None:
    for side, names in (("has", has), ("lacks", lacks)):
        for cls in names:
            rep.entries.append(
                Entry(
                    side,
                    cls,
                    False,
                    f"evidence on a prefix of {seq.K} terms is not a proof: {D.TITLES[cls]} is a property of the "
                    "infinite sequence",
                )
            )
    if "evidence" in obj:
        rep.entries.extend(verify_records(seq, obj["evidence"], f"{path}: evidence"))
    if "consequence" in obj:
        raise ExcitationFormatError(f"{path}: consequence", "a prefix file carries evidence, not a consequence")


def check_file(path: str | Path, *, max_bytes: int = MAX_BYTES) -> CheckReport:
    """Read and check one certificate file (see the module docstring)."""
    p = Path(path)
    try:
        obj = read_json(p, max_bytes)
    except CaseFormatError as exc:
        rep = CheckReport(str(p))
        rep.malformed = str(exc)
        return rep
    return check_document(obj, str(p))


def document(
    seq: Family | Prefix,
    certificates: dict[str, Certificate],
    *,
    has: list[str] | None = None,
    lacks: list[str] | None = None,
    undecided: dict[str, str] | None = None,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """A document (``dict``) from a sequence and its certificates; ``has``/``lacks`` default to
    every certificate's class."""
    has = has if has is not None else [c for c in D.CLASSES if c in certificates and certificates[c].holds]
    lacks = lacks if lacks is not None else [c for c in D.CLASSES if c in certificates and not certificates[c].holds]
    out: dict[str, Any] = {"schema": SCHEMA, "sequence": seq.to_json(), "has": has, "lacks": lacks}
    out["certificates"] = {c: certificates[c].to_json() for c in D.CLASSES if c in certificates}
    if undecided:
        out["undecided"] = dict(undecided)
    for k, v in (extra or {}).items():
        if k not in _KEYS:
            raise ValueError(f"unknown document field {k!r}")
        out[k] = v
    return out


def write_document(path: str | Path, doc: dict[str, Any]) -> Path:
    """Write a document by the output rules of :mod:`oracles.outputs` (atomically; a device or FIFO
    written through, a symlink followed, never renamed over)."""
    from oracles.outputs import write_output

    p = Path(path)
    if not p.parent.exists():
        p.parent.mkdir(parents=True, exist_ok=True)
    write_output(p, json.dumps(doc, indent=1, sort_keys=False) + "\n", what="--out")
    return p
