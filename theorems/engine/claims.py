"""Claims of the thesis: declarations, relations and the registry (the engine's public API).

A *claim* is one statement of the thesis -- a theorem, a lemma, one displayed step of a proof,
an example's parameter set, a behaviour an example describes -- declared once with a decorator
on the function that checks it.  The check returns :class:`~theorems.engine.evidence.Evidence`; the
engine (:mod:`theorems.engine.run`), never the claim, turns evidence into a verdict.

Declaring a claim
-----------------
A claim is a record.  There is one way to declare it: a call of :func:`claim` at the top level of
the module named by its id (see :func:`module_of`), or a row of a :func:`table` where claims
differ only in parameters, an equation number or a threshold.  ``checks=`` lists the evidence
sources (numbers decided as given, relations fuzzed, statements proved and quick-checked, seeded
simulations, and :class:`~theorems.engine.sources.Computed` for a check written as a function --
see :mod:`theorems.engine.sources`); the engine runs them in order::

    from theorems.engine import claim
    from theorems.engine.sources import Proved

    claim(
        "ch3.mrls.proof.sigma-chain", chapter=3, section="3.5", label="Theorem 3.1 (MRLS)",
        equations=("(3.15)",), kind="proof step", form="inequality",
        statement="0 < sigma(alpha) < (1 - alpha) sigma(0) < sigma(0)  (3.15)",
        uses=("ch3.mrls.proof.sqrt-chain",), checks=[Proved(STMT, strategy)],
        title="(3.15) from (3.33)-(3.35)",
        notes="What only a person can say: a typo, a reading, why a finding matters.",
    )

Nothing about a claim is written twice: its documentation (:attr:`Claim.doc`, ``ltf show``, the
site, ``docs/``) is generated from these fields and from what each evidence source says it
computes and trusts (``describe()``); a person writes only ``title`` and ``notes``.

Where a claim is declared
-------------------------
The id is ``ch<N>.<topic>.<name>``; the module that declares it is the longest prefix of the id's
segments (the whole id included) that names a module of :mod:`theorems.thesis` (:func:`module_of`),
as Python resolves a dotted name: ``ch4.vrf.thm3`` in ``ch4/vrf.py``; ``ch4.rate.thm5.proof.chain``
in ``ch4/rate/thm5.py``; ``ch4.rate.cor41`` in the package module ``ch4/rate/__init__.py`` (there
is no module ``cor41``).  Segments with a ``-`` never name a module.
Modules whose name starts with ``_`` are chapter-only helpers and declare nothing.

Fields (all in the JSON report, see the README section "Verifying the thesis: ltf verify"):

``id``           stable identifier, ``ch<N>.<topic>.<name>``; corrected forms end in ``.corrected``.
``ref``          :class:`Ref`: chapter, section, label *as printed* plus the result it belongs to
                 (chapter 3 prints "Theorem 3.1" three times: "Theorem 3.1 (MRLS)"), equations.
``kind``         one of :data:`KINDS` (theorem, lemma, proposition, corollary, proof step,
                 example, remark, definition).
``form``         what sort of statement it is, one of :data:`FORMS` (identity, equality,
                 inequality, limit, asymptotic, existence, parameters, number, behaviour,
                 well-formed, statement).
``statement``    the statement as printed, in words, with its equation numbers.
``reading``      how the printed text is read where it is ambiguous (empty when it is not).
``uses``         ids of the claims it rests on: a proof step uses its theorem's hypotheses, a
                 theorem uses its proof steps.  A refuted claim among them is a *proof gap*.
``corrects``     for a corrected form, the id of the printed claim it corrects.
``relations``    name -> :class:`Relation`: the computable relations the check decides and that a
                 witness file names; ``ltf replay`` recomputes a witness through them only.  Those of
                 the ``checks=`` sources are registered with them.
``origin``       where the claim is declared: the file (relative to the repository root) and the line
                 of its :func:`claim` call or :func:`table` row, as ``path:line``.
``title``        one line in words: what the claim is (the summary of its generated documentation).
``notes``        free text for what only a person can say (typos, readings, why a finding matters).

Relations
---------
A :class:`Relation` maps exact inputs (``fractions.Fraction`` or nested lists of them) and a
number backend (:mod:`oracles.numerics.backends`) to a :class:`Measure`: a signed margin and the test it
must pass (``"> 0"``, ``">= 0"`` or ``"== 0"``), plus named quantities for the report.  The same
relation runs in the fuzzer (Arb balls, so each case is decided rigorously), in the certified
check of given numbers, and in replay.  :func:`relation` is a decorator for writing one.

Registry
--------
:data:`REGISTRY` collects every claim declared with :func:`claim`; :func:`load_all` imports the
claim modules -- every module of the chapter packages ``theorems.thesis.ch<N>`` and their
subpackages, found by walking them, so a new topic is one new module and no list to edit -- and
then resolves ``uses``/``corrects`` in the registry (a claim module never imports another for its
side effects).  Tests and tools may build their own :class:`Registry` and pass ``registry=`` to
:func:`claim`.

Generated documentation
-----------------------
:attr:`Claim.doc` renders :data:`TEMPLATE_SECTIONS` from the fields: Statement (as printed),
Reading, Checks and Trust (from the evidence sources' ``describe()``), Notes.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, Protocol, runtime_checkable

from oracles.numerics.backends import Backend
from theorems.engine.budget import Context

#: The sign test of a :class:`Measure`'s margin.
Test = Literal[">0", ">=0", "==0"]

__all__ = [
    "Test",
    "KINDS",
    "FORMS",
    "TEMPLATE_SECTIONS",
    "Ref",
    "Claim",
    "Measure",
    "Relation",
    "Registry",
    "REGISTRY",
    "ClaimError",
    "EvidenceSource",
    "Hypothesis",
    "hypothesis",
    "hypothesis_holds",
    "guarded_relation",
    "UNEVALUABLE",
    "claim",
    "table",
    "module_of",
    "origin_path",
    "relation",
    "load_all",
    "claim_modules",
]

KINDS = ("theorem", "lemma", "proposition", "corollary", "proof step", "example", "remark", "definition")
FORMS = (
    "identity",
    "equality",
    "inequality",
    "limit",
    "asymptotic",
    "existence",
    "parameters",
    "number",
    "behaviour",
    "well-formed",
    "statement",
)

#: the sections of a claim's generated documentation (:attr:`Claim.doc`), in their order
TEMPLATE_SECTIONS = ("Statement", "Reading", "Checks", "Trust", "Notes")

_ID = re.compile(r"^ch\d+(\.[a-z0-9][a-z0-9-]*)+$")


class ClaimError(ValueError):
    """A claim declaration is malformed (bad id, unknown kind, duplicate id, ...)."""


@dataclass(frozen=True)
class Ref:
    """Where a claim is printed: chapter, section, label as printed (with its result), equations."""

    chapter: int
    section: str
    label: str
    equations: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        return {
            "chapter": self.chapter,
            "section": self.section,
            "label": self.label,
            "equations": list(self.equations),
        }


@dataclass(frozen=True)
class Measure:
    """Result of a relation on one input in one backend.

    ``margin`` is a backend number; the relation holds iff ``margin > 0`` (``test=">0"``),
    ``margin >= 0`` (``">=0"``) or ``margin == 0`` (``"==0"``).  ``scale`` (a float) normalises the
    margin into the *slack* the fuzzer minimises.  ``outside`` names a hypothesis the input breaks
    (the relation is then not evaluated and the case does not count).
    """

    margin: Any = None
    test: Test = ">0"
    quantities: Mapping[str, Any] = field(default_factory=dict)
    scale: float = 1.0
    outside: str | None = None


@dataclass(frozen=True)
class Relation:
    """A named computable relation ``fn(backend, inputs) -> Measure`` with its printed text."""

    name: str
    text: str
    fn: Callable[[Any, Mapping[str, Any]], Measure]
    #: what replay of this relation trusts (e.g. "Arb balls", "float64 simulation (seeded)")
    trust: str = "Arb ball arithmetic from exact inputs"
    #: whether the relation needs a real backend ("arb"/"exact"/"mpmath") or runs in float64
    numeric: Literal["backend", "float"] = "backend"
    #: ``limits(inputs) -> reason | None``: resource bounds on inputs read from a file (a simulation's
    #: horizon and seeds within the claim's largest budget), checked by replay before any work
    limits: Callable[[Mapping[str, Any]], str | None] | None = None

    def __call__(self, b: Backend, inputs: Mapping[str, Any]) -> Measure:
        return self.fn(b, inputs)


def relation(name: str, text: str, *, trust: str | None = None, numeric: str = "backend") -> Callable:
    """Decorator: turn ``fn(backend, inputs) -> Measure`` into a :class:`Relation`."""

    def wrap(fn: Callable[[Any, Mapping[str, Any]], Measure]) -> Relation:
        kw: dict[str, Any] = {"numeric": numeric}
        if trust is not None:
            kw["trust"] = trust
        return Relation(name, text, fn, **kw)

    return wrap


@dataclass(frozen=True)
class Hypothesis:
    """A named hypothesis of a claim: ``fn(backend, inputs)`` returns a :class:`Measure` whose margin
    passes its test exactly when the hypothesis holds (or a bool for a structural condition).

    ``relations`` names the relations it constrains (all of the claim's when empty).  A witness must
    satisfy every hypothesis *certainly* (a ball that cannot decide counts as outside).
    """

    name: str
    text: str
    fn: Callable[[Any, Mapping[str, Any]], Any]
    relations: tuple[str, ...] = ()

    def applies_to(self, relation_name: str) -> bool:
        return not self.relations or relation_name in self.relations


def hypothesis(name: str, text: str, *, relations: Iterable[str] = ()) -> Callable:
    """Decorator: turn ``fn(backend, inputs) -> Measure | bool`` into a :class:`Hypothesis`."""

    def wrap(fn: Callable[[Any, Mapping[str, Any]], Any]) -> Hypothesis:
        return Hypothesis(name, text, fn, tuple(relations))

    return wrap


def hypothesis_holds(h: Hypothesis, b: Backend, inputs: Mapping[str, Any]) -> bool:
    """Whether ``h`` certainly holds on ``inputs`` in backend ``b`` (raises
    :class:`~oracles.numerics.backends.UndecidableError` when a ball cannot decide, so precision is raised)."""
    from theorems.engine.numeric import hypothesis_status

    m = h.fn(b, inputs)
    if isinstance(m, bool):
        return m
    if m.outside:
        return False
    return hypothesis_status(m.margin, m.test)


#: What an ``outside`` of :func:`guarded_relation` says when a hypothesis cannot be evaluated on the
#: inputs at all (inputs of another shape: a list where a number belongs): a malformed input, not a
#: case outside the hypotheses.
UNEVALUABLE = "cannot be evaluated"


def guarded_relation(rel: Relation, hyps: Iterable[Hypothesis]) -> Relation:
    """``rel`` preceded by the hypotheses that apply to it: an input that breaks one is outside."""
    hs = tuple(h for h in hyps if h.applies_to(rel.name))
    if not hs:
        return rel
    inner = rel.fn

    def fn(b: Backend, inputs: Mapping[str, Any]) -> Measure:
        from oracles.numerics.exact import NotSymmetricError

        for h in hs:
            try:
                ok = hypothesis_holds(h, b, inputs)
            except NotSymmetricError as exc:  # a definiteness hypothesis on a matrix that is not symmetric
                return Measure(outside=f"{h.name} ({exc})")
            except (KeyError, IndexError, TypeError, ValueError) as exc:  # inputs of another shape
                why = " ".join(str(exc).split())[:120] or type(exc).__name__
                return Measure(outside=f"{h.name} ({UNEVALUABLE}: {why})")
            if not ok:
                return Measure(outside=h.name)
        return inner(b, inputs)

    fn.__name__ = getattr(inner, "__name__", rel.name)
    return replace(rel, fn=fn)


@runtime_checkable
class EvidenceSource(Protocol):
    """A declarative evidence source of ``claim(checks=...)``: the relations it decides (registered
    with the claim, so a witness names them) and the evidence it yields for a context."""

    relations: tuple[Relation, ...]

    def evidence(self, ctx: Context) -> Iterable[Any]: ...


_ROOT = Path(__file__).resolve().parents[2]


def origin_path(path: str | Path) -> str:
    """``path`` relative to the repository root (as POSIX), or as given when it lies outside it."""
    p = Path(path).resolve()
    try:
        return p.relative_to(_ROOT).as_posix()
    except ValueError:
        return p.as_posix()


@dataclass(frozen=True)
class Claim:
    """One claim of the thesis: a record of where it is printed, what it states and how it is checked."""

    id: str
    ref: Ref
    kind: str
    form: str
    statement: str
    uses: tuple[str, ...] = ()
    corrects: str | None = None
    reading: str = ""
    relations: Mapping[str, Relation] = field(default_factory=dict)
    #: ``path:line`` of the declaring call, the path relative to the repository root
    origin: str = ""
    #: the evidence sources, run in order by :meth:`evidence`
    sources: tuple[Any, ...] = ()
    #: the hypotheses every witness of the claim must satisfy (enforced on its relations)
    hypotheses: tuple[Hypothesis, ...] = ()
    #: non-empty for a labelled variant: what it changes (a configuration, horizon, threshold or
    #: criterion the thesis does not print); a variant's failure is never a finding
    variant: str = ""
    #: results the claim refers to without resting on them (an example's numbers checked against a
    #: theorem's hypotheses refer to the theorem; they do not use its conclusion)
    about: tuple[str, ...] = ()
    #: one line in words: what the claim is
    title: str = ""
    #: what only a person can say (typos, readings, why a finding matters)
    notes: str = ""

    def checks(self) -> list[tuple[str, str]]:
        """``(what is computed, what it trusts)`` for each evidence source, from its ``describe()``."""
        out = []
        for src in self.sources:
            describe = getattr(src, "describe", None)
            out.append(describe() if describe else (type(src).__name__, ""))
        return out

    @property
    def doc(self) -> str:
        """The claim's documentation, generated from its fields (:data:`TEMPLATE_SECTIONS`)."""
        eqs = " ".join(self.ref.equations)
        head = self.title or f"{self.ref.label} {eqs}".strip()
        parts = [head, ""]

        def section(name: str, body: str) -> None:
            if body.strip():
                parts.extend([name, "-" * len(name), body.strip(), ""])

        section("Statement", self.statement)
        section("Reading", self.reading)
        checks = self.checks()
        section("Checks", "\n".join(f"* {what}" for what, _ in checks))
        trusts = list(dict.fromkeys(t for _, t in checks if t))
        section("Trust", "\n".join(f"* {t}" for t in trusts))
        section("Notes", self.notes)
        return "\n".join(parts).rstrip() + "\n"

    def evidence(self, ctx: Context) -> Iterator[Any]:
        """Run the check: every evidence source in order."""
        for src in self.sources:
            yield from src.evidence(ctx)

    def declaration(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "ref": self.ref.as_dict(),
            "kind": self.kind,
            "form": self.form,
            "statement": self.statement,
            "reading": self.reading,
            "uses": list(self.uses),
            "corrects": self.corrects,
            "relations": {name: r.text for name, r in self.relations.items()},
            "hypotheses": [{"name": h.name, "text": h.text} for h in self.hypotheses],
            "variant": self.variant,
            "about": list(self.about),
            "origin": self.origin,
            "title": self.title,
            "notes": self.notes,
            "checks": [{"computes": what, "trusts": trust} for what, trust in self.checks()],
        }


class Registry:
    """Claims by id, in declaration order."""

    def __init__(self) -> None:
        self._claims: dict[str, Claim] = {}

    def add(self, c: Claim) -> Claim:
        if c.id in self._claims:
            raise ClaimError(f"duplicate claim id {c.id!r}")
        self._claims[c.id] = c
        return c

    def get(self, claim_id: str) -> Claim:
        try:
            return self._claims[claim_id]
        except KeyError:
            raise KeyError(f"no claim with id {claim_id!r}") from None

    def __contains__(self, claim_id: object) -> bool:
        return claim_id in self._claims

    def __iter__(self) -> Iterator[Claim]:
        return iter(self._claims.values())

    def __len__(self) -> int:
        return len(self._claims)

    def ids(self) -> list[str]:
        return list(self._claims)

    def select(
        self, *, chapter: int | None = None, ids: Iterable[str] | None = None, closure: bool = True
    ) -> list[Claim]:
        """Claims of a chapter and/or with the given ids; with ``closure`` also every claim they use."""
        chosen: list[str] = []
        if ids:
            for i in ids:
                self.get(i)
                chosen.append(i)
        else:
            chosen = [c.id for c in self if chapter is None or c.ref.chapter == chapter]
        if closure:
            seen = set()
            stack = list(chosen)
            while stack:
                i = stack.pop()
                if i in seen or i not in self._claims:
                    continue
                seen.add(i)
                stack.extend(self._claims[i].uses)
                corrected = self._claims[i].corrects
                if corrected:
                    stack.append(corrected)
            chosen = [c.id for c in self if c.id in seen]
        return [self._claims[i] for i in chosen]

    def dangling(self) -> list[tuple[str, str]]:
        """``(claim, missing id)`` for every ``uses``/``corrects`` that names no registered claim."""
        out = []
        for c in self:
            for u in (*c.uses, *((c.corrects,) if c.corrects else ()), *c.about):
                if u not in self._claims:
                    out.append((c.id, u))
        return out


#: The registry of the thesis's claims, filled by :func:`claim` as the modules of
#: :mod:`theorems.thesis` are imported (:func:`load_all`).
REGISTRY = Registry()


def claim(
    id: str,
    *,
    chapter: int,
    section: str,
    label: str,
    equations: Iterable[str] = (),
    kind: str,
    form: str,
    statement: str,
    uses: Iterable[str] = (),
    corrects: str | None = None,
    reading: str = "",
    relations: Iterable[Relation] | Mapping[str, Relation] = (),
    checks: Iterable[EvidenceSource] = (),
    hypotheses: Iterable[Hypothesis] = (),
    variant: str = "",
    about: Iterable[str] = (),
    title: str = "",
    notes: str = "",
    registry: Registry | None = None,
    _depth: int = 1,
) -> Claim:
    """Declare a claim: build its record and register it (see the module docstring).

    Parameters
    ----------
    id : str
        ``ch<N>.<topic>.<name>``; corrected forms end in ``.corrected``.
    chapter, section, label, equations
        Where it is printed (:class:`Ref`).
    kind, form, statement, reading, uses, corrects
        See the module docstring.
    relations : iterable of Relation
        Relations a :class:`~theorems.engine.sources.Computed` check decides (those of the other
        sources are added).
    checks : iterable of EvidenceSource
        The evidence, run in order.
    hypotheses : iterable of Hypothesis
        Every hypothesis of the claim, of the result it belongs to and of the definitions it
        invokes, as predicates on its relations' inputs: a case outside them is discarded by the
        fuzzer, and ``ltf replay`` refuses a witness outside them.
    variant : str
        Non-empty for a labelled variant (what it changes with respect to the thesis).
    about : iterable of str
        Ids the claim refers to without resting on them (not rolled up).
    title, notes : str
        What a person adds: a one-line title, and free notes.
    registry : Registry, optional
        Where to register (default :data:`REGISTRY`).

    Returns
    -------
    Claim
        The registered record.

    Raises
    ------
    ClaimError
        A malformed declaration (bad id, unknown kind or form, empty statement, a source that is
        not an :class:`EvidenceSource`, two relations of one name).
    """
    if not _ID.match(id):
        raise ClaimError(f"claim id {id!r}: expected ch<N>.<topic>.<name> in lowercase, digits and '-'")
    if not id.startswith(f"ch{chapter}."):
        raise ClaimError(f"claim id {id!r} does not start with ch{chapter}.")
    if kind not in KINDS:
        raise ClaimError(f"claim {id}: kind {kind!r} not in {KINDS}")
    if form not in FORMS:
        raise ClaimError(f"claim {id}: form {form!r} not in {FORMS}")
    if not statement.strip():
        raise ClaimError(f"claim {id}: empty statement")
    rels = dict(relations) if isinstance(relations, Mapping) else {r.name: r for r in relations}
    sources = tuple(checks)
    for src in sources:
        if not isinstance(src, EvidenceSource):
            raise ClaimError(f"claim {id}: checks= item {src!r} is not an evidence source")
        for r in src.relations:
            if r.name in rels and rels[r.name].text != r.text:
                raise ClaimError(f"claim {id}: two different relations named {r.name!r}")
            rels.setdefault(r.name, r)
    hyps = tuple(hypotheses)
    for h in hyps:
        if not isinstance(h, Hypothesis):
            raise ClaimError(f"claim {id}: hypotheses= item {h!r} is not a Hypothesis")
        unknown = [r for r in h.relations if r not in rels]
        if unknown:
            raise ClaimError(f"claim {id}: hypothesis {h.name!r} names unknown relations {unknown}")
    rels = {name: guarded_relation(r, hyps) for name, r in rels.items()}
    frame = sys._getframe(_depth)
    where = f"{origin_path(frame.f_code.co_filename)}:{frame.f_lineno}"
    c = Claim(
        id=id,
        ref=Ref(int(chapter), str(section), label, tuple(equations)),
        kind=kind,
        form=form,
        statement=" ".join(statement.split()),
        uses=tuple(uses),
        corrects=corrects,
        reading=" ".join(reading.split()),
        relations=rels,
        origin=where,
        sources=sources,
        hypotheses=hyps,
        variant=" ".join(variant.split()),
        about=tuple(about),
        title=" ".join(title.split()),
        notes=inspect.cleandoc(notes),
    )
    return (REGISTRY if registry is None else registry).add(c)


def table(columns: Iterable[str], rows: Iterable[Iterable[Any]], **common: Any) -> list[Claim]:
    """Declare claims that differ only in some fields: one :func:`claim` per row.

    ``columns`` names the fields a row gives (the first is ``id``, a literal in the row); ``common``
    holds the fields every row shares.  A row's field overrides a common one.

    >>> table(("id", "equations", "statement"), [("ch3.ex1.a", ("(3.45)",), "...")], chapter=3, ...)  # doctest: +SKIP
    """
    cols = tuple(columns)
    if not cols or cols[0] != "id":
        raise ClaimError("table: the first column is the id")
    out = []
    for row in rows:
        values = tuple(row)
        if len(values) != len(cols):
            raise ClaimError(f"table row {values[:1]}: {len(values)} fields for the {len(cols)} columns {cols}")
        out.append(claim(**{**common, **dict(zip(cols, values, strict=True))}, _depth=2))
    return out


def module_of(claim_id: str, modules: Iterable[str]) -> str | None:
    """The module that declares ``claim_id``: the longest prefix of its segments (the whole id
    included) that is one of ``modules`` (dotted names relative to :mod:`theorems.thesis`), or ``None``."""
    known = set(modules)
    segs = claim_id.split(".")
    for i in range(len(segs), 0, -1):
        name = ".".join(segs[:i])
        if name in known:
            return name
    return None


_LOADED = False
_CHAPTER = re.compile(r"^ch\d+$")


def claim_modules() -> list[str]:
    """Names of the claim modules: every module under the chapter packages ``theorems.thesis.ch<N>``
    (subpackages included), in a stable order."""
    pkg = importlib.import_module("theorems.thesis")
    out: list[str] = []
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if not (info.ispkg and _CHAPTER.match(info.name)):
            continue
        chap = importlib.import_module(f"theorems.thesis.{info.name}")
        out.append(chap.__name__)
        for sub in sorted(pkgutil.walk_packages(chap.__path__, prefix=chap.__name__ + "."), key=lambda m: m.name):
            if not any(part.startswith("_") for part in sub.name.split(".")):  # chapter-only helpers
                out.append(sub.name)
    return out


def load_all() -> Registry:
    """Import every claim module (:func:`claim_modules`), check that every ``uses``/``corrects``
    names a registered claim, and return :data:`REGISTRY`.

    Raises
    ------
    ClaimError
        A ``uses`` or ``corrects`` that names no registered claim.
    """
    global _LOADED
    if not _LOADED:
        for name in claim_modules():
            importlib.import_module(name)
        missing = REGISTRY.dangling()
        if missing:
            raise ClaimError("uses/corrects naming no claim: " + ", ".join(f"{a} -> {b}" for a, b in missing))
        _LOADED = True
    return REGISTRY
