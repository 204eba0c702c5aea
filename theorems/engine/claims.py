"""Claims of the thesis: declarations, relations and the registry (the engine's public API).

A *claim* is one statement of the thesis -- a theorem, a lemma, one displayed step of a proof,
an example's parameter set, a behaviour an example describes -- declared once with a decorator
on the function that checks it.  The check returns :class:`~theorems.engine.evidence.Evidence`; the
engine (:mod:`theorems.engine.run`), never the claim, turns evidence into a verdict.

Declaring a claim
-----------------
There is one way: the decorator :func:`claim` on the check function, in the module
``theorems/thesis/ch<N>/<topic>.py`` (or the package ``ch<N>/<topic>/``) of the claim's id
``ch<N>.<topic>.<name>``.  Its docstring follows :data:`TEMPLATE`; ``checks=`` lists the
declarative evidence sources (numbers decided as given, relations fuzzed, statements proved and
quick-checked -- see :mod:`theorems.engine.sources`), and the body yields any further
evidence.  The engine runs the sources in order, then the body::

    from theorems.engine import claim
    from theorems.engine.sources import Fuzzed, Given, Proved

    @claim(
        "ch3.mrls.sigma-bounds",                      # stable id: ch<chapter>.<topic>.<name>
        chapter=3, section="3.5", label="Theorem 3.1 (MRLS)", equations=("(3.14)", "(3.15)"),
        kind="theorem", form="inequality",
        statement="0 < sigma(alpha) < (1 - alpha) sigma(0) < sigma(0)  (3.15)",
        uses=("ch3.mrls.proof.3-20", ...),            # ids of the claims it rests on
        checks=[Proved(STMT, strategy)],              # evidence sources (their relations are registered)
    )
    def check_sigma_bounds(ctx):
        '''<one docstring layout, see TEMPLATE below>'''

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
                 of its decorator, as ``path:line`` (``ltf show``, ``ltf list --format json``).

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

Docstring template of a check function (PEPit's layout, made explicit)
----------------------------------------------------------------------
See :data:`TEMPLATE`.  Sections: Statement (as printed, equation numbers), Reading (only if
the print is ambiguous), Checks (what is computed, by which method), Trust (what the verdict
rests on), Notes (typos, findings).
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, Protocol, runtime_checkable

__all__ = [
    "KINDS",
    "FORMS",
    "TEMPLATE",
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
    "claim",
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

TEMPLATE = """One-line summary naming the thesis result and equation numbers.

Statement
---------
The statement as printed, with its equation numbers.

Reading
-------
How an ambiguous print is read (omit when unambiguous).

Checks
------
What is computed and by which method (symbolic, decision, certified, exact, fuzz, simulation).

Trust
-----
What the verdict rests on (sympy, z3 nlsat, Arb balls, exact rationals, hypothesis, float64).

Notes
-----
Typos and findings.
"""

#: the sections of :data:`TEMPLATE`, in their order (Statement, Checks and Trust are required)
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
    test: Literal[">0", ">=0", "==0"] = ">0"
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

    def __call__(self, b: Any, inputs: Mapping[str, Any]) -> Measure:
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


def hypothesis_holds(h: Hypothesis, b: Any, inputs: Mapping[str, Any]) -> bool:
    """Whether ``h`` certainly holds on ``inputs`` in backend ``b`` (raises
    :class:`~oracles.numerics.backends.UndecidableError` when a ball cannot decide, so precision is raised)."""
    from theorems.engine.numeric import hypothesis_status

    m = h.fn(b, inputs)
    if isinstance(m, bool):
        return m
    if m.outside:
        return False
    return hypothesis_status(m.margin, m.test)


def guarded_relation(rel: Relation, hyps: Iterable[Hypothesis]) -> Relation:
    """``rel`` preceded by the hypotheses that apply to it: an input that breaks one is outside."""
    hs = tuple(h for h in hyps if h.applies_to(rel.name))
    if not hs:
        return rel
    inner = rel.fn

    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        for h in hs:
            try:
                ok = hypothesis_holds(h, b, inputs)
            except (KeyError, IndexError, TypeError, ValueError) as exc:  # inputs of another shape
                return Measure(outside=f"{h.name} (cannot be evaluated: {type(exc).__name__})")
            if not ok:
                return Measure(outside=h.name)
        return inner(b, inputs)

    fn.__name__ = getattr(inner, "__name__", rel.name)
    return replace(rel, fn=fn)


CheckFn = Callable[[Any], Iterable[Any] | None]


@runtime_checkable
class EvidenceSource(Protocol):
    """A declarative evidence source of ``claim(checks=...)``: the relations it decides (registered
    with the claim, so a witness names them) and the evidence it yields for a context."""

    relations: tuple[Relation, ...]

    def evidence(self, ctx: Any) -> Iterable[Any]: ...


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
    """One claim of the thesis: its declaration and the function that checks it."""

    id: str
    ref: Ref
    kind: str
    form: str
    statement: str
    check: CheckFn
    uses: tuple[str, ...] = ()
    corrects: str | None = None
    reading: str = ""
    relations: Mapping[str, Relation] = field(default_factory=dict)
    #: ``path:line`` of the declaring decorator, the path relative to the repository root
    origin: str = ""
    #: the declarative evidence sources, run by :meth:`evidence` before the body
    sources: tuple[Any, ...] = ()
    #: the hypotheses every witness of the claim must satisfy (enforced on its relations)
    hypotheses: tuple[Hypothesis, ...] = ()
    #: non-empty for a labelled variant: what it changes (a configuration, horizon, threshold or
    #: criterion the thesis does not print); a variant's failure is never a finding
    variant: str = ""
    #: results the claim refers to without resting on them (an example's numbers checked against a
    #: theorem's hypotheses refer to the theorem; they do not use its conclusion)
    about: tuple[str, ...] = ()

    @property
    def doc(self) -> str:
        return inspect.cleandoc(self.check.__doc__ or "")

    def evidence(self, ctx: Any) -> Iterator[Any]:
        """Run the check: every source of ``checks=`` in order, then the body's own evidence."""
        for src in self.sources:
            yield from src.evidence(ctx)
        out = self.check(ctx)
        if out is not None:
            yield from out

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
                if self._claims[i].corrects:
                    stack.append(self._claims[i].corrects)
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
    registry: Registry | None = None,
) -> Callable[[CheckFn], CheckFn]:
    """Declare a claim on its check function and register it (see the module docstring).

    Parameters
    ----------
    id : str
        ``ch<N>.<topic>.<name>``; corrected forms end in ``.corrected``.
    chapter, section, label, equations
        Where it is printed (:class:`Ref`).
    kind, form, statement, reading, uses, corrects
        See the module docstring.
    relations : iterable of Relation
        Relations the body decides (those of ``checks`` are added).
    checks : iterable of EvidenceSource
        Declarative evidence, run in order before the body.
    hypotheses : iterable of Hypothesis
        Every hypothesis of the claim, of the result it belongs to and of the definitions it
        invokes, as predicates on its relations' inputs: a case outside them is discarded by the
        fuzzer, and ``ltf replay`` refuses a witness outside them.
    variant : str
        Non-empty for a labelled variant (what it changes with respect to the thesis).
    about : iterable of str
        Ids the claim refers to without resting on them (not rolled up).
    registry : Registry, optional
        Where to register (default :data:`REGISTRY`).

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
    reg = REGISTRY if registry is None else registry

    def wrap(fn: CheckFn) -> CheckFn:
        path = inspect.getsourcefile(fn) or fn.__code__.co_filename
        where = f"{origin_path(path)}:{fn.__code__.co_firstlineno}"
        reg.add(
            Claim(
                id=id,
                ref=Ref(int(chapter), str(section), label, tuple(equations)),
                kind=kind,
                form=form,
                statement=" ".join(statement.split()),
                check=fn,
                uses=tuple(uses),
                corrects=corrects,
                reading=" ".join(reading.split()),
                relations=rels,
                origin=where,
                sources=sources,
                hypotheses=hyps,
                variant=" ".join(variant.split()),
                about=tuple(about),
            )
        )
        return fn

    return wrap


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
