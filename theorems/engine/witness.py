"""Witness files: writing them, reading them as untrusted input, and replaying them.

A witness file is JSON with the fields of :class:`~theorems.engine.evidence.Witness` and
``"schema": "ltf-witness/1"``.  Reading follows an explicit grammar and nothing else:

* the file is at most 4 MB of UTF-8 JSON, an object with exactly the known keys;
* ``claim`` is looked up by id in the registry -- no module named in the file is ever imported;
* ``relation`` must be one of that claim's declared relations;
* ``inputs`` is an object whose keys are identifiers and whose values are decimal or rational
  strings (or nested lists of them), parsed by :func:`oracles.numerics.backends.parse_exact` -- never
  ``eval``, ``sympify`` or ``pickle``.

:func:`replay` recomputes the relation on the exact inputs with Arb balls at increasing precision
(or exact rationals) and says whether the refutation stands: the relation must *certainly* fail.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from theorems.engine.claims import UNEVALUABLE, Measure, Registry, Relation
from theorems.engine.evidence import Witness
from theorems.engine.numeric import Decision, decide, exact_inputs

__all__ = [
    "WitnessError",
    "witness_file_prefix",
    "witness_file_name",
    "witness_text",
    "write_witness",
    "read_witness",
    "replay",
    "ReplayResult",
    "hypotheses_broken",
    "is_claim_id",
    "MAX_BYTES",
    "MAX_ID",
]

MAX_BYTES = 4 * 1024 * 1024
_KEYS_REQUIRED = {"schema", "claim", "relation", "inputs", "test", "margin"}
_KEYS_OPTIONAL = {"text", "radius", "quantities", "backend", "precision_bits", "found_by"}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}", re.ASCII)
_ID = re.compile(r"ch[0-9]{1,3}(\.[a-z0-9][a-z0-9-]*)+", re.ASCII)
#: Longest claim id (it becomes a file name of the witness folder and of the site).
MAX_ID = 160


class WitnessError(ValueError):
    """A witness file does not follow the grammar (the message says where)."""


def _safe_name(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", s)


def witness_file_prefix(claim_id: str) -> str:
    """The start of the names of a claim's witness files (``<claim>.``)."""
    return _safe_name(claim_id) + "."


def is_claim_id(text: Any) -> bool:
    """Whether ``text`` is a claim id ``ch<N>.<topic>...``: ASCII, at most :data:`MAX_ID` characters,
    nothing after the last segment (a trailing newline is not an id)."""
    return isinstance(text, str) and len(text) <= MAX_ID and _ID.fullmatch(text) is not None


def witness_file_name(w: Witness, *, index: int = 0) -> str:
    """The file name of ``w`` in a witness folder: ``<claim>.<relation>[.<index>].json``."""
    suffix = f".{index}" if index else ""
    return f"{witness_file_prefix(w.claim)}{_safe_name(w.relation)}{suffix}.json"


def witness_text(w: Witness) -> str:
    """The JSON text of a witness file."""
    return json.dumps(w.as_dict(), indent=2, sort_keys=False) + "\n"


def write_witness(w: Witness, directory: str | Path, *, index: int = 0, outputs: Any = None) -> Path:
    """Write ``w`` as :func:`witness_file_name` in ``directory`` (created) by the output rules of
    :mod:`oracles.outputs` (a symlink or anything but a regular file at that name is refused); with
    ``outputs`` (an :class:`~oracles.outputs.OutputSet`) the file is staged and appears at its commit.
    Return the path."""
    from oracles.outputs import OutputSet, check_folder

    d = check_folder(directory, what="--witness-dir")
    path = d / witness_file_name(w, index=index)
    out = outputs if outputs is not None else OutputSet()
    out.stage(path, witness_text(w), what="witness file", follow_symlinks=False)
    if outputs is None:
        out.commit()
    return path


def _check_value(v: Any, where: str, depth: int = 0) -> Any:
    if depth > 4:
        raise WitnessError(f"{where}: nesting deeper than 4")
    if isinstance(v, list):
        if len(v) > 10_000:
            raise WitnessError(f"{where}: list longer than 10000")
        return [_check_value(x, f"{where}[{i}]", depth + 1) for i, x in enumerate(v)]
    if type(v) is str:  # a JSON string (a JSON number token is refused: the schema asks for exact strings)
        if len(v) > 20_000:
            raise WitnessError(f"{where}: number string longer than 20000 characters")
        try:
            return exact_inputs(v)
        except ValueError as exc:
            raise WitnessError(f"{where}: {exc}") from None
    raise WitnessError(f"{where}: expected a decimal or rational string (or a list of them), found {type(v).__name__}")


def read_witness(path: str | Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """Parse a witness file: (raw fields, exact inputs).  Raises :class:`WitnessError`."""
    from oracles.files import CaseFormatError, read_json

    try:  # a regular file, size- and depth-limited, ASCII numbers with bounded exponents, no duplicates
        raw = read_json(path, MAX_BYTES, max_depth=8)
    except CaseFormatError as exc:
        raise WitnessError(str(exc)) from None
    if not isinstance(raw, dict):
        raise WitnessError(f"{path}: top level must be an object")
    if raw.get("schema") == "ltf-witness-manifest/1":
        raise WitnessError(f"{path}: a run's manifest, not a witness; replay the witness files it lists")
    keys = set(raw)
    missing = _KEYS_REQUIRED - keys
    if missing:
        raise WitnessError(f"{path}: missing keys {sorted(missing)}")
    unknown = keys - _KEYS_REQUIRED - _KEYS_OPTIONAL
    if unknown:
        raise WitnessError(f"{path}: unknown keys {sorted(unknown)}")
    if raw["schema"] != "ltf-witness/1":
        raise WitnessError(f"{path}: schema {raw['schema']!r}, expected 'ltf-witness/1'")
    for k in ("claim", "relation", "test", "margin"):
        if not isinstance(raw[k], str):
            raise WitnessError(f"{path}: {k} must be a string")
    for k in ("text", "radius", "backend", "found_by"):
        if k in raw and not isinstance(raw[k], str):
            raise WitnessError(f"{path}: {k} must be a string")
    if not is_claim_id(raw["claim"]):
        raise WitnessError(f"{path}: claim {raw['claim'][:80]!r} is not a claim id")
    if raw["test"] not in (">0", ">=0", "==0"):
        raise WitnessError(f"{path}: test {raw['test']!r} not one of >0, >=0, ==0")
    if not isinstance(raw["inputs"], dict):
        raise WitnessError(f"{path}: inputs must be an object")
    inputs = {}
    for k, v in raw["inputs"].items():
        if not _NAME.fullmatch(k):
            raise WitnessError(f"{path}: input name {k!r} is not an identifier")
        inputs[k] = _check_value(v, f"inputs.{k}")
    return raw, inputs


@dataclass(frozen=True)
class ReplayResult:
    stands: bool
    claim: str
    relation: str
    decision: Decision
    message: str


def replay(path: str | Path, registry: Registry, *, max_prec: int = 8192) -> ReplayResult:
    """Recompute a witness; ``stands`` is True iff the relation certainly fails on its inputs."""
    raw, inputs = read_witness(path)
    cid = raw["claim"]
    if cid not in registry:
        raise WitnessError(f"{path}: no claim {cid!r} in the registry")
    claim = registry.get(cid)
    rel = claim.relations.get(raw["relation"])
    if rel is None:
        raise WitnessError(f"{path}: claim {cid} has no relation {raw['relation']!r} (has {sorted(claim.relations)})")
    if rel.limits is not None:  # e.g. a simulation's horizon and seeds within the claim's largest budget
        why = rel.limits(inputs)
        if why:
            raise WitnessError(f"{path}: inputs: {why}")
    try:
        d = decide(rel, inputs, start_prec=256, max_prec=max_prec, try_exact=True, refine_equalities=True)
    except (KeyError, TypeError, IndexError, ValueError, ArithmeticError, AttributeError) as exc:
        why = " ".join(str(exc).split())[:200]
        raise WitnessError(f"{path}: inputs do not fit relation {rel.name}: {type(exc).__name__}: {why}") from None
    if d.status == "outside" and f"({UNEVALUABLE}:" in (d.outside or ""):
        raise WitnessError(f"{path}: inputs do not fit the claim: hypothesis {d.outside}")
    if d.status == "fails":
        mismatch = _stored_mismatch(raw, d)
        if mismatch:
            msg = f"refutation not accepted: the relation fails, but {mismatch}"
            return ReplayResult(False, cid, rel.name, d, msg)
        msg = f"refutation stands: {rel.text} fails ({d.test}), margin {d.margin} +/- {d.radius} [{d.backend}]"
        return ReplayResult(True, cid, rel.name, d, msg)
    if d.status == "outside":
        msg = f"refutation does not stand: outside hypothesis {d.outside}"
    elif d.status == "holds":
        msg = f"refutation does not stand: {rel.text} holds, margin {d.margin}"
    elif d.status == "consistent":
        msg = f"refutation does not stand: {rel.text} holds to within the ball radius {d.radius}"
    else:
        msg = f"refutation not confirmed: undecided at {d.precision_bits} bits (margin {d.margin} +/- {d.radius})"
    return ReplayResult(False, cid, rel.name, d, msg)


def _stored_mismatch(raw: Mapping[str, Any], d: Decision) -> str:
    """How the file's stored test and margin disagree with the recomputed ones ('' when they agree)."""
    from oracles.numerics.backends import parse_exact

    if raw["test"] != d.test:
        return f"the file's test {raw['test']!r} is not the relation's {d.test!r}"
    try:
        stored, now = parse_exact(raw["margin"].strip()), parse_exact(str(d.margin).strip())
    except (ValueError, ArithmeticError):
        return f"the file's margin {raw['margin'][:60]!r} is not a number"
    try:  # a ball's radius; float relations (simulations) report their backend there, and re-run exactly
        radius = parse_exact(str(d.radius).strip())
    except ValueError:
        radius = Fraction(0)
    tol = abs(now) * Fraction(1, 10**30) + radius
    if abs(stored - now) > tol:
        return (
            f"the file's margin {raw['margin'][:60]} differs from the recomputed {str(d.margin)[:60]} (edited or stale)"
        )
    return ""


def hypotheses_broken(claim: Any, relation: str, inputs: Mapping[str, Any], *, max_prec: int = 4096) -> list[str]:
    """The names of the claim's hypotheses (those applying to ``relation``) that ``inputs`` do not
    certainly satisfy -- empty for a witness that stands on inputs the thesis allows."""
    out = []
    for h in claim.hypotheses:
        if not h.applies_to(relation):
            continue

        def fn(b: Any, inp: Mapping[str, Any], h: Any = h) -> Measure:
            m = h.fn(b, inp)
            if isinstance(m, bool):
                return Measure(margin=b.num(1 if m else -1), test=">0")
            return m

        d = decide(Relation(h.name, h.text, fn), inputs, start_prec=256, max_prec=max_prec, try_exact=True)
        if d.status != "holds":
            out.append(h.name)
    return out


def stored_summary(raw: Mapping[str, Any]) -> str:
    return f"{raw.get('claim')} / {raw.get('relation')}: stored margin {raw.get('margin')}"
