"""The generator of certified counterexamples: sequences that separate the conditions of chapter 7.

``generate(has=["GPE-2"], lacks=["WPE"], n=2, seed=3)`` returns a :class:`Generated`: a seeded
family of the requested level, its certificates for *every* class (each accepted by the kernel),
the RLS consequence ((7.9)-(7.10), exact or Arb) and the document of schema ``ltf-excitation/1``
that ``ltf excitation check`` accepts.  The output depends only on the arguments and the seed.

Levels of the hierarchy ``PE => WPE <=> MEOP <=> (7.15) => GPE-2 => GPE-1`` and the families used
(``--param family=NAME`` picks one; the other parameters below override the seeded draws):

=====  ===========================  ==========================================================================
level  has / lacks                  families (parameters)
=====  ===========================  ==========================================================================
5      PE                           ``periodic``: a constant weight on a cycle of spanning directions
                                    (``period``); ``rotation`` (n >= 2): ``R^k e e^T R^-k``, ``R`` the
                                    rational Cayley transform of a skew matrix (``rotation=t`` for n = 2:
                                    ``cos = (1 - t^2)/(1 + t^2)``; ``a,b,c`` for n = 3)
4      WPE, not PE                  ``decay``: ``(k+1)^(-p)``, ``0 < p <= 1`` (``decay``), on a cycle of
                                    directions; ``pulses``: pulses at ``g m(m+1)/2 + m`` (``growth`` g; g = 1
                                    is the thesis's ``1, 0, 1, 0, 0, 1, ...``) with weights ``(m+1)^(-p)``,
                                    ``0 <= p <= 1``, directions alternating; ``rotation-decay`` (n >= 2)
3      GPE-2, not WPE               ``summable``: ``(floor(k/r)+1)^(-p)``, ``1 < p <= 2`` (``decay``, ``repeat``
                                    r; r = 2, p = 2 is the thesis's ``1, 1, 1/4, 1/4, ...``); for n >= 2 the
                                    weight sits on one direction ``u`` of a rational orthogonal basis, the
                                    others persistently excited
2      GPE-1, not GPE-2             ``fast``: ``(k+1)^(-p)``, ``p > 2`` (``decay``), or ``r^k`` (``ratio``), same
                                    layout
1      not GPE-1                    ``finite``: given matrices for ``k < K0`` (``support``), then nothing (n = 1)
                                    or only a proper subspace excited (n >= 2)
=====  ===========================  ==========================================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from oracles.excitation import definitions as D
from oracles.excitation import grammar as G
from oracles.excitation import linalg as L
from oracles.excitation.certificates import document
from oracles.excitation.deciders import Decision, decide
from oracles.excitation.rls_consequence import consequence
from oracles.excitation.sequences import Family, Pattern, Term, validate

__all__ = ["Generated", "GenerationError", "generate", "build", "FAMILIES", "level_of", "separable_pairs", "PARAMS"]

FAMILIES: dict[int, tuple[str, ...]] = {
    5: ("periodic", "rotation"),
    4: ("decay", "pulses", "rotation-decay"),
    3: ("summable",),
    2: ("fast",),
    1: ("finite",),
}

PARAMS = ("family", "decay", "growth", "repeat", "ratio", "period", "support", "rotation", "steps")


class GenerationError(ValueError):
    """A request the generator cannot meet (inconsistent classes, bad parameters)."""


@dataclass
class Generated:
    """The generator's output: the family, its classification and the file's document."""

    family: Family
    decision: Decision
    document: dict[str, Any]
    level: int
    kind: str


def level_of(has: list[str], lacks: list[str], n: int) -> int:
    """The level of the hierarchy a sequence must sit at to have ``has`` and lack ``lacks``."""
    for c in has + lacks:
        if c not in D.CLASSES:
            raise GenerationError(f"unknown class {c!r} (one of {', '.join(D.CLASSES)})")
        if not D.applicable(c, n):
            raise GenerationError(f"{c} (Definition 11) is defined for n = 1 only; here n = {n}")
    both = set(has) & set(lacks)
    if both:
        raise GenerationError(f"{sorted(both)[0]} is requested in both --has and --lacks")
    for a in has:
        for b in lacks:
            if D.implies(a, b):
                raise GenerationError(f"no sequence has {a} but lacks {b}: {D.implication_reason(a, b)}")
    if has:
        return max(D.LEVEL[c] for c in has)
    if lacks:
        return min(D.LEVEL[c] for c in lacks) - 1
    return 4


def separable_pairs(n: int) -> list[tuple[str, str]]:
    """Every ``(A, B)`` with ``A`` not implying ``B``: the pairs the chapter's classes separate."""
    cl = D.classes_for(n)
    return [(a, b) for a in cl for b in cl if a != b and not D.implies(a, b)]


def _q(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _param(
    params: dict[str, str], key: str, default: Fraction, lo: Fraction, hi: Fraction, *, strict_lo: bool = False
) -> Fraction:
    if key not in params:
        return default
    try:
        v = Fraction(params[key])
    except (ValueError, ZeroDivisionError):
        raise GenerationError(f"--param {key}={params[key]}: expected a rational number") from None
    if v < lo or v > hi or (strict_lo and v == lo):
        op = "<" if strict_lo else "<="
        raise GenerationError(f"--param {key}={params[key]}: this family needs {lo} {op} {key} <= {hi}")
    return v


def _iparam(params: dict[str, str], key: str, default: int, lo: int, hi: int) -> int:
    if key not in params:
        return default
    try:
        v = int(params[key])
    except ValueError:
        raise GenerationError(f"--param {key}={params[key]}: expected an integer") from None
    if not (lo <= v <= hi):
        raise GenerationError(f"--param {key}={params[key]}: expected {lo} <= {key} <= {hi}")
    return v


def _directions(rng: np.random.Generator, n: int, T: int) -> list[tuple[Fraction, ...]]:
    """``T >= n`` small integer vectors spanning ``R^n`` (the first ``n`` already do)."""
    while True:
        V = rng.integers(-2, 3, size=(T, n))
        if np.all(np.any(V != 0, axis=1)) and np.linalg.matrix_rank(V[:n].astype(float)) == n:
            return [tuple(Fraction(int(v)) for v in row) for row in V]


_SKEW = (Fraction(1, 2), Fraction(1, 3), Fraction(2), Fraction(3), Fraction(-1, 2), Fraction(-2), Fraction(0))


def _orthogonal(rng: np.random.Generator, n: int) -> L.QMat:
    """A rational orthogonal matrix (Cayley transform of a seeded skew matrix) with no column along
    a coordinate axis (the skew entries avoid +-1, which give quarter turns for n = 2)."""
    if n == 1:
        return L.eye(1)
    while True:
        skew = [_SKEW[int(i)] for i in rng.integers(0, len(_SKEW), size=n * (n - 1) // 2)]
        Q = L.cayley(skew, n)
        if all(sum(1 for i in range(n) if Q[i][j] != 0) >= 2 for j in range(n)):
            return Q


def build(
    level: int, kind: str, n: int, rng: np.random.Generator, params: dict[str, str]
) -> tuple[Family, dict[str, str]]:
    """The family ``kind`` at ``level`` in ``N^n`` with seeded parameters (see the module docstring).
    Returns the family and the parameters used (as text)."""
    used: dict[str, str] = {}
    if kind == "periodic":
        T = _iparam(params, "period", int(rng.integers(n, n + 2)), n, 12)
        c = Fraction(int(rng.choice([1, 2, 3])), int(rng.choice([1, 2])))
        used.update(period=str(T), weight=_q(c))
        if n == 1:
            vecs = [(Fraction(1),)] + [(Fraction(0),)] * (T - 1)
        else:
            vecs = _directions(rng, n, T)
        t = Term("smooth", G.const(c), Pattern.vectors_(vecs) if T > 1 else Pattern.vector(vecs[0]))
        return validate(Family(n, (t,), name=f"periodic (period {T})")), used
    if kind in ("rotation", "rotation-decay"):
        if n < 2:
            raise GenerationError(f"the {kind} family needs n >= 2")
        if "rotation" in params:
            try:
                skew = [Fraction(v) for v in params["rotation"].split(",")]
            except (ValueError, ZeroDivisionError):
                raise GenerationError(f"--param rotation={params['rotation']}: expected rationals a,b,...") from None
            if len(skew) != n * (n - 1) // 2 or not any(skew) or any(abs(v) > 1000 for v in skew):
                raise GenerationError(
                    f"--param rotation: {n * (n - 1) // 2} rationals (the skew matrix of the Cayley transform), "
                    "not all 0"
                )
            R = L.cayley(skew, n)
            used["rotation"] = params["rotation"]
        else:
            R = _orthogonal(rng, n)
        if R == L.eye(n):
            R = L.cayley([1] + [0] * (n * (n - 1) // 2 - 1), n)
        e = tuple(Fraction(int(i == 0)) for i in range(n))
        if kind == "rotation":
            w = G.const(1)
            used["weight"] = "1"
        else:
            p = _param(
                params,
                "decay",
                Fraction(int(rng.choice([2, 3, 4])), 4),
                Fraction(0),
                Fraction(1),
                strict_lo=True,
            )
            w = G.parse(f"(k + 1)^(-{_q(p)})")
            used["decay"] = _q(p)
        t = Term("smooth", w, Pattern("rotation", (L.outer(e),), R=R))
        used["R"] = str(L.mat_text(R))
        return validate(Family(n, (t,), name=kind)), used
    if kind == "decay":
        p = _param(
            params,
            "decay",
            [Fraction(1), Fraction(1, 2), Fraction(2, 3), Fraction(3, 4)][int(rng.integers(0, 4))],
            Fraction(0),
            Fraction(1),
            strict_lo=True,
        )
        used["decay"] = _q(p)
        pat = Pattern.vector([1]) if n == 1 else Pattern.vectors_(_directions(rng, n, n + int(rng.integers(0, 2))))
        t = Term("smooth", G.parse(f"(k + 1)^(-{_q(p)})"), pat)
        return validate(Family(n, (t,), name=f"decay (k+1)^(-{_q(p)})")), used
    if kind == "pulses":
        g = _iparam(params, "growth", int(rng.integers(1, 4)), 1, 20)
        p = _param(
            params,
            "decay",
            [Fraction(0), Fraction(1, 2), Fraction(1)][int(rng.integers(0, 3))],
            Fraction(0),
            Fraction(1),
        )
        used.update(growth=str(g), decay=_q(p))
        at = G.parse("m*(m + 3)/2" if g == 1 else f"{g}*m*(m + 1)/2 + m", variables=("m",))
        w = G.parse("1" if p == 0 else f"(m + 1)^(-{_q(p)})", variables=("m",))
        pat = Pattern.vector([1]) if n == 1 else Pattern.vectors_(_directions(rng, n, n))
        t = Term("pulse", w, pat, at=at)
        return validate(Family(n, (t,), name=f"pulses at {G.unparse(at)}")), used
    if kind in ("summable", "fast"):
        if kind == "summable":
            p = _param(
                params,
                "decay",
                [Fraction(2), Fraction(3, 2), Fraction(5, 3)][int(rng.integers(0, 3))],
                Fraction(1),
                Fraction(2),
                strict_lo=True,
            )
            r = _iparam(params, "repeat", int(rng.choice([1, 2, 3])), 1, 50)
            w = G.parse(f"(k + 1)^(-{_q(p)})")
            used.update(decay=_q(p), repeat=str(r))
        else:
            r = 1
            if "ratio" in params or ("decay" not in params and rng.integers(0, 2) == 0):
                q = _param(
                    params,
                    "ratio",
                    [Fraction(1, 2), Fraction(2, 3), Fraction(9, 10)][int(rng.integers(0, 3))],
                    Fraction(0),
                    Fraction(1),
                    strict_lo=True,
                )
                if q == 1:
                    raise GenerationError("--param ratio must be < 1")
                w = G.parse(f"({_q(q)})^k")
                used["ratio"] = _q(q)
            else:
                p = _param(
                    params,
                    "decay",
                    [Fraction(3), Fraction(5, 2), Fraction(4)][int(rng.integers(0, 3))],
                    Fraction(2),
                    Fraction(20),
                    strict_lo=True,
                )
                w = G.parse(f"(k + 1)^(-{_q(p)})")
                used["decay"] = _q(p)
        if n == 1:
            t = Term("smooth", w, Pattern.vector([1]), repeat=r)
            return validate(Family(1, (t,), name=f"{kind} {G.unparse(w)}")), used
        Q = _orthogonal(rng, n)
        cols = [tuple(Q[i][j] for i in range(n)) for j in range(n)]
        u, rest = cols[0], cols[1:]
        persistent = Term("smooth", G.const(1), Pattern.vectors_(rest) if len(rest) > 1 else Pattern.vector(rest[0]))
        losing = Term("smooth", w, Pattern.vector(u), repeat=r)
        used["u"] = "(" + ", ".join(_q(v) for v in u) + ")"
        return validate(
            Family(n, (persistent, losing), name=f"{kind}: {G.unparse(w)} along u, the rest persistent")
        ), used
    if kind == "finite":
        K0 = _iparam(params, "support", int(rng.integers(2, 6)), 1, 200)
        used["support"] = str(K0)
        vals = []
        for _ in range(K0):
            v = rng.integers(-2, 3, size=n)
            if not np.any(v):
                v[0] = 1
            vals.append(L.outer(tuple(Fraction(int(x)) for x in v)))
        terms = [Term("initial", values=tuple(vals))]
        if n >= 2:
            Q = _orthogonal(rng, n)
            cols = [tuple(Q[i][j] for i in range(n)) for j in range(n)]
            terms.append(Term("smooth", G.const(1), Pattern.vectors_(cols[1:]) if n > 2 else Pattern.vector(cols[1])))
            used["annihilated"] = "(" + ", ".join(_q(v) for v in cols[0]) + ")"
        return validate(
            Family(
                n, tuple(terms), name=f"finite support ({K0} steps)" + (", then a proper subspace" if n >= 2 else "")
            )
        ), used
    raise GenerationError(f"unknown family {kind!r}")


def generate(
    has: list[str],
    lacks: list[str],
    *,
    n: int = 1,
    seed: int = 0,
    params: dict[str, str] | None = None,
    steps: int = 48,
) -> Generated:
    """A family that has every class of ``has`` and lacks every class of ``lacks``, certified.

    Raises
    ------
    GenerationError
        For unknown or inconsistent classes, a dimension out of range, or bad parameters.
    """
    params = dict(params or {})
    bad = set(params) - set(PARAMS)
    if bad:
        raise GenerationError(f"unknown --param {sorted(bad)[0]!r} (known: {', '.join(PARAMS)})")
    if not (1 <= n <= 6):
        raise GenerationError(f"--n {n}: expected 1 <= n <= 6")
    steps = _iparam(params, "steps", steps, 4, 2000)
    level = level_of(list(has), list(lacks), n)
    kinds = [k for k in FAMILIES[level] if n >= 2 or not k.startswith("rotation")]
    if "family" in params:
        kind = params["family"]
        owner = next((lv for lv, ks in FAMILIES.items() if kind in ks), None)
        if owner is None:
            raise GenerationError(
                f"unknown family {kind!r} (known: {', '.join(k for ks in FAMILIES.values() for k in ks)})"
            )
        if owner != level:
            raise GenerationError(f"the {kind} family sits at level {owner}, the request needs level {level}")
        kinds = [kind]
    last = ""
    for attempt in range(8):
        rng = np.random.default_rng([seed, level, n, attempt])
        kind = kinds[int(rng.integers(0, len(kinds)))]
        fam, used = build(level, kind, n, rng, params)
        dec = decide(fam)
        missing = [c for c in has if c not in dec.has] + [c for c in lacks if c not in dec.lacks]
        if missing:
            last = f"{kind}: {', '.join(missing)} not certified ({dec.summary()})"
            continue
        cons = consequence(fam, dec.certificates, K=steps)
        gen = {
            "has": list(has),
            "lacks": list(lacks),
            "n": n,
            "seed": seed,
            "family": kind,
            "level": level,
            "params": used,
        }
        doc = document(fam, dec.certificates, undecided=dec.undecided, extra={"consequence": cons, "generator": gen})
        return Generated(fam, dec, doc, level, kind)
    raise GenerationError(f"no certified family found for this request ({last})")
