"""Evidence returned by checks, and the rules by which the engine turns evidence into verdicts.

Evidence (what a check found)
-----------------------------
Each :class:`Evidence` names its ``method`` (:data:`METHODS`), its ``outcome`` (the relation
``holds``, ``fails``, the input is ``inapplicable``, or the method was ``inconclusive`` -- a z3
``unknown``, a ball that straddles 0), its ``scope`` (``universal``: a proof for all inputs the
hypotheses allow; ``lemma``: a proof of a stated reduction of the claim, such as the scalar core
of a matrix statement, which leaves the claim itself at most supported; ``given``: a statement about given numbers;
``instances``: N sampled cases),
and ``trusts``: what the result rests on.  A failing outcome must carry a witness.

Verdicts (decided here, never written by a check)
--------------------------------------------------
Per evidence (:func:`evidence_verdict`):

===================================  ===========
outcome holds, symbolic/decision,    proved
scope universal
outcome holds, scope given, any      certified
rigorous method (symbolic, decision,
certified, exact)
outcome holds, fuzz / simulation /   supported
montecarlo / float evidence
outcome fails (with witness)         refuted
outcome holds, scope lemma (a proof   lemma (does not make the claim proved)
of a stated reduction, e.g. the
scalar core of a matrix step)
outcome inapplicable                 inapplicable
outcome inconclusive                 inconclusive
===================================  ===========

Each piece of evidence has a ``role``: ``statement`` (it decides the display as printed) or
``justification`` (it decides the argument the thesis gives for the display: a termwise
inequality offered for a limit, the implication a step is said to follow from).

Per claim (:func:`claim_verdict`, the claim's *own* verdict):

* ``refuted`` if statement evidence refutes -- ``ill-formed`` instead when the claim's form is
  ``well-formed`` (the printed formula does not typecheck: shapes, undefined symbols);
* else ``inapplicable`` if the given numbers break a hypothesis;
* else the weakest, over the statements the evidence concerns (their ``statement`` keys), of the
  strongest verdict each statement reached: ``proved`` only if every statement is proved (and every
  proof was quick-checked by fuzzing the same statement), then ``certified``, ``supported``;
  ``unchecked`` when no statement has evidence;
* a claim whose statement is proved, certified or supported while justification evidence refutes
  is ``unjustified``: true (or supported) as printed, but its stated justification fails on a
  witness.

``error`` marks a bug, never a finding: the check raised, a refutation came without a witness, a
proof was not quick-checked, a proof and a refutation concern the same statement, or a
justification failed with no evidence about the statement itself.

The headline verdict (:func:`roll_up`) takes the claims a claim uses into account: a claim rests
on what it uses, so it is ``proved`` or ``certified`` only if every claim it uses is proved or
certified, otherwise at most ``supported``; it is ``ill-formed (rests on X)`` when it uses an
ill-formed claim; its own verdict is kept.  A claim that holds while a claim it uses is refuted or
unjustified (or itself has a gap) carries a *proof gap* (:func:`proof_gaps`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "METHODS",
    "OUTCOMES",
    "SCOPES",
    "VERDICTS",
    "Witness",
    "Evidence",
    "ROLES",
    "FINDINGS",
    "evidence_verdict",
    "claim_verdict",
    "roll_up",
    "proof_gaps",
]

METHODS = ("symbolic", "decision", "certified", "exact", "fuzz", "simulation", "montecarlo")
OUTCOMES = ("holds", "fails", "inapplicable", "inconclusive")
SCOPES = ("universal", "lemma", "given", "instances")
VERDICTS = (
    "proved",
    "certified",
    "supported",
    "unjustified",
    "refuted",
    "ill-formed",
    "inapplicable",
    "unchecked",
    "error",
)
ROLES = ("statement", "justification")
#: verdicts that are findings about the thesis (when the claim is not a labelled variant)
FINDINGS = ("refuted", "unjustified", "ill-formed")

_RIGOROUS = ("symbolic", "decision", "certified", "exact")
_PROOF = ("symbolic", "decision")


@dataclass(frozen=True)
class Witness:
    """A refutation: exact inputs, the violated relation, its margin, quantities at high precision.

    ``inputs`` map names to exact decimal or rational strings (or nested lists of them);
    ``quantities`` map names to decimal strings; ``margin`` is the signed margin of the relation
    (it holds iff ``margin > 0`` / ``>= 0`` / ``== 0`` as ``test`` says) with its ball radius.
    ``path`` is set once the engine has written the file.
    """

    claim: str
    relation: str
    text: str
    inputs: Mapping[str, Any]
    test: str
    margin: str
    radius: str = "0"
    quantities: Mapping[str, str] = field(default_factory=dict)
    backend: str = "arb"
    precision_bits: int | None = None
    found_by: str = ""
    path: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "schema": "ltf-witness/1",
            "claim": self.claim,
            "relation": self.relation,
            "text": self.text,
            "test": self.test,
            "inputs": dict(self.inputs),
            "margin": self.margin,
            "radius": self.radius,
            "quantities": dict(self.quantities),
            "backend": self.backend,
            "precision_bits": self.precision_bits,
            "found_by": self.found_by,
        }


@dataclass(frozen=True)
class Evidence:
    """What one check found (see the module docstring for the fields' meaning)."""

    method: str
    outcome: str
    summary: str
    scope: str = "instances"
    trusts: tuple[str, ...] = ()
    statement: str | None = None
    witness: Witness | None = None
    hypothesis: str | None = None
    cases: int | None = None
    best_target: float | None = None
    confidence: float | None = None
    details: Mapping[str, Any] = field(default_factory=dict)
    elapsed: float = 0.0
    role: str = "statement"

    def __post_init__(self) -> None:
        if self.role not in ROLES:
            raise ValueError(f"evidence role {self.role!r} not in {ROLES}")
        if self.method not in METHODS:
            raise ValueError(f"evidence method {self.method!r} not in {METHODS}")
        if self.outcome not in OUTCOMES:
            raise ValueError(f"evidence outcome {self.outcome!r} not in {OUTCOMES}")
        if self.scope not in SCOPES:
            raise ValueError(f"evidence scope {self.scope!r} not in {SCOPES}")
        if not self.trusts:
            raise ValueError(f"evidence ({self.method}: {self.summary}) must state its trust base")
        if self.outcome == "inapplicable" and not self.hypothesis:
            raise ValueError("inapplicable evidence must name the hypothesis that is broken")

    @property
    def verdict(self) -> str:
        return evidence_verdict(self)

    def with_witness_path(self, path: str) -> Evidence:
        from dataclasses import replace

        assert self.witness is not None
        return replace(self, witness=replace(self.witness, path=path))

    def as_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "method": self.method,
            "verdict": self.verdict,
            "outcome": self.outcome,
            "summary": self.summary,
            "scope": self.scope,
            "trusts": list(self.trusts),
            "statement": self.statement,
            "role": self.role,
            "elapsed": round(self.elapsed, 4),
        }
        for key in ("hypothesis", "cases", "best_target", "confidence"):
            v = getattr(self, key)
            if v is not None:
                d[key] = v
        if self.details:
            d["details"] = dict(self.details)
        if self.witness is not None:
            d["witness"] = self.witness.path
        return d


def evidence_verdict(ev: Evidence) -> str:
    """The verdict one piece of evidence supports on its own (see the module docstring)."""
    if ev.outcome == "fails":
        return "refuted" if ev.witness is not None else "error"
    if ev.outcome == "inapplicable":
        return "inapplicable"
    if ev.outcome == "inconclusive":
        return "inconclusive"
    if ev.method in _PROOF and ev.scope == "universal":
        return "proved"
    if ev.scope == "lemma":
        return "lemma"
    if ev.method in _RIGOROUS and ev.scope in ("given", "universal"):
        return "certified"
    return "supported"


def claim_verdict(evidence: Iterable[Evidence], *, form: str = "statement") -> tuple[str, list[str]]:
    """The claim's own verdict from all its evidence, and the reasons for an ``error`` (empty otherwise)."""
    evs = list(evidence)
    errors: list[str] = []
    for e in evs:
        if e.verdict == "error":
            errors.append(f"{e.method} evidence failed without a witness: {e.summary}")
    stmt = [e for e in evs if e.role == "statement"]
    just = [e for e in evs if e.role == "justification"]
    proved_keys = {e.statement for e in stmt if e.verdict == "proved"}
    refuted_keys = {e.statement for e in stmt if e.verdict == "refuted"}
    for key in proved_keys & refuted_keys:
        errors.append(f"statement {key!r} is both proved and refuted: a bug in a check")
    fuzzed = {e.statement for e in evs if e.method == "fuzz" and e.outcome == "holds"}
    for e in evs:
        if e.verdict in ("proved", "lemma") and e.statement not in fuzzed:
            errors.append(f"proof of {e.statement!r} ({e.method}) was not quick-checked by fuzzing the same statement")
    if errors:
        return "error", errors
    verdicts = [e.verdict for e in stmt]
    if "refuted" in verdicts:
        return ("ill-formed" if form == "well-formed" else "refuted"), []
    if "inapplicable" in verdicts:
        return "inapplicable", []
    # every statement the claim's evidence concerns must reach the level claimed: a claim with two
    # statements, one proved and one only fuzzed, is supported
    rank = {"proved": 3, "certified": 2, "supported": 1}
    best: dict[Any, int] = {}
    for e in stmt:
        if e.verdict == "lemma":
            continue
        best[e.statement] = max(best.get(e.statement, 0), rank.get(e.verdict, 0))
    level = min(best.values()) if best else 0
    if any(e.verdict == "refuted" for e in just):
        if level == 0:
            return "error", ["a justification was refuted but nothing decides the statement it justifies"]
        return "unjustified", []
    if not best:
        return "unchecked", []
    return {3: "proved", 2: "certified", 1: "supported", 0: "unchecked"}[level], []


_STRENGTH = {"proved": 3, "certified": 2, "supported": 1}
_BY_STRENGTH = {3: "proved", 2: "certified", 1: "supported"}


def roll_up(own: Mapping[str, str], uses: Mapping[str, Iterable[str]]) -> dict[str, tuple[str, tuple[str, ...]]]:
    """Headline verdicts: ``{claim: (verdict, rests_on)}`` from the claims' own verdicts and uses.

    * a claim that uses an ill-formed claim (transitively) is ``ill-formed``, resting on the claims
      whose own verdict is ``ill-formed`` at the bottom of the chain;
    * a proved, certified or supported claim is no stronger than the weakest claim it uses: a use
      that is not proved or certified (supported, refuted, unjustified, inapplicable, unchecked,
      error) caps it at ``supported``;
    * every other own verdict is its headline.

    Uses that are not in ``own`` (claims not run) are ignored; cycles are cut.
    """
    memo: dict[str, tuple[str, tuple[str, ...]]] = {}

    def visit(cid: str, stack: frozenset[str]) -> tuple[str, tuple[str, ...]]:
        if cid in memo:
            return memo[cid]
        v = own[cid]
        rests: list[str] = [cid] if v == "ill-formed" else []
        cap = 3
        for u in uses.get(cid, ()):
            if u not in own or u in stack:
                continue
            hu, ru = visit(u, stack | {u})
            if hu == "ill-formed":
                rests.extend(x for x in ru if x not in rests)
            cap = min(cap, _STRENGTH.get(hu, 1))
        if rests:
            out = ("ill-formed", tuple(rests))
        elif v in _STRENGTH:
            out = (_BY_STRENGTH[min(_STRENGTH[v], cap)], ())
        else:
            out = (v, ())
        memo[cid] = out
        return out

    return {cid: visit(cid, frozenset({cid})) for cid in own}


def proof_gaps(verdicts: Mapping[str, str], uses: Mapping[str, Iterable[str]]) -> dict[str, list[str]]:
    """For each claim that holds (proved, certified, supported): the refuted or unjustified claims it
    rests on.

    A used claim counts when it is refuted or unjustified, or itself has a gap (transitively); the
    list names the refuted and unjustified claims at the bottom of each chain.
    """
    memo: dict[str, list[str]] = {}

    def refuted_below(cid: str, stack: frozenset[str]) -> list[str]:
        if cid in memo:
            return memo[cid]
        out: list[str] = []
        for u in uses.get(cid, ()):
            if u in stack or u not in verdicts:
                continue
            if verdicts[u] in ("refuted", "unjustified"):
                out.append(u)
            out.extend(x for x in refuted_below(u, stack | {u}) if x not in out)
        memo[cid] = sorted(set(out), key=out.index)
        return memo[cid]

    gaps = {}
    for cid, v in verdicts.items():
        if v in ("proved", "certified", "supported"):
            below = refuted_below(cid, frozenset({cid}))
            if below:
                gaps[cid] = below
    return gaps
