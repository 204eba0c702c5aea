"""Chapter 3 as printed: symbols, the defined quantities (3.6), (3.7), (3.13), (3.14), the
theorems' hypotheses, and strategies that reach their edges.

Everything here is written from the printed text (sympy expressions and backend formulas), never
from the estimators of :mod:`estimators`, which may embody a reading.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import lam_max, lam_min, to_fmpq

R = sp.Rational
alpha, gamma, beta, delta = sp.symbols("alpha gamma beta delta", real=True)
lam, x, y, mu, P, G, phi, eps, eta = sp.symbols("lam x y mu P G phi eps eta", real=True)

# ---- MRLS, section 3.5 -----------------------------------------------------------------------
#: sqrt((gamma - 1)^2 + 4 beta delta), the root in (3.13) and (3.22)
F = sp.sqrt((gamma - 1) ** 2 + 4 * beta * delta)
#: (3.13) as printed
ALPHA_BAR = 2 * (F * (2 - gamma - F) + gamma - 1) / (1 - (2 - gamma - F) ** 2)


def sigma(a: Any) -> sp.Expr:
    """(3.14): sigma(a) = (gamma - 1 - a + sqrt((gamma - 1 - a)^2 + 4 beta delta)) / (2 delta)."""
    return (gamma - 1 - a + sp.sqrt((gamma - 1 - a) ** 2 + 4 * beta * delta)) / (2 * delta)


SIGMA_A = sigma(alpha)
SIGMA_0 = sigma(0)

#: Hypotheses of Theorem 3.1 (MRLS) before alpha is chosen, in the order printed.
MRLS_H = (
    ("beta > 0", beta > 0),
    ("delta > 0", delta > 0),
    ("gamma >= 1", gamma >= 1),
    ("gamma < 3/2", gamma < R(3, 2)),
    ("(3.12) gamma + 2 beta delta < 3/2", gamma + 2 * beta * delta < R(3, 2)),
)
#: ... and with alpha in (0, alpha_bar).
MRLS_HA = (*MRLS_H, ("alpha > 0", alpha > 0), ("alpha < alpha_bar (3.13)", alpha < ALPHA_BAR))
MRLS_V = (gamma, beta, delta)
MRLS_VA = (gamma, beta, delta, alpha)


def arb_lower(xb: flint.arb) -> Fraction:
    """Exact rational lower end of an Arb ball."""
    if not xb.is_finite():
        raise ValueError(f"ball {xb} is not finite")
    m, e = xb.lower().mid().man_exp()
    m, e = int(m), int(e)
    return Fraction(m) * (Fraction(2) ** e)


def alpha_bar_lower(g: Fraction, b: Fraction, d: Fraction) -> Fraction:
    """A rational lower bound of (3.13) (Arb at 256 bits), for drawing alpha below alpha_bar."""
    with flint.ctx.workprec(256):
        G_ = flint.arb(to_fmpq(g))
        rad = (g - 1) ** 2 + 4 * b * d  # exact, so a tiny positive radicand stays positive
        f = flint.arb(to_fmpq(rad)).sqrt()
        ab = 2 * (1 - f) / (3 - G_ - f)  # (3.13) simplified: numerator 2(b + f)(1 - f), denominator (b + f)(2 - b - f)
        return max(Fraction(0), arb_lower(ab))


@st.composite
def mrls_params(draw: Any, with_alpha: bool = True) -> dict[str, Fraction]:
    """(gamma, beta, delta[, alpha]) satisfying the MRLS hypotheses, reaching every edge:
    gamma = 1 exactly and gamma near 3/2, beta delta near 0 and near its bound (3.12), delta tiny
    and huge, alpha near 0 and near alpha_bar."""
    g = draw(st.one_of(st.just(Fraction(1)), S.interval(1, Fraction(3, 2), lo_closed=True)))
    bd_max = (Fraction(3, 2) - g) / 2
    t = draw(S.unit())
    d = draw(S.positive(-9, 9))
    b = t * bd_max / d
    out = {"gamma": g, "beta": b, "delta": d}
    if with_alpha:
        out["alpha"] = draw(S.unit()) * alpha_bar_lower(g, b, d)
    return out


# ---- EFRA, section 3.4 -----------------------------------------------------------------------
#: (3.6) and (3.7) as printed
SIGMA_E = (alpha - gamma) / (2 * delta) * (sp.sqrt(1 + 4 * beta * delta / (alpha - gamma) ** 2) - 1)
NU = gamma / (2 * delta) * (1 + sp.sqrt(1 + 4 * beta * delta / gamma**2))
EFRA_H = (
    ("alpha > 0", alpha > 0),
    ("alpha < 1", alpha < 1),
    ("gamma > 0", gamma > 0),
    ("gamma < alpha", gamma < alpha),
    ("beta > 0", beta > 0),
    ("delta > 0", delta > 0),
    (
        "(3.5) (alpha - gamma)^2 + 4 beta delta < (1 - alpha)^2",
        (alpha - gamma) ** 2 + 4 * beta * delta < (1 - alpha) ** 2,
    ),
)
EFRA_V = (alpha, gamma, beta, delta)


@st.composite
def efra_params(draw: Any) -> dict[str, Fraction]:
    """(alpha, gamma, beta, delta) satisfying the EFRA hypotheses (3.5), reaching the edges."""
    a = draw(S.interval(0, 1))
    g_lo = max(Fraction(0), 2 * a - 1)  # (3.5) needs alpha - gamma < 1 - alpha
    g = draw(S.interval(g_lo, a)) if g_lo < a else a / 2
    dq = (1 - a) ** 2 - (a - g) ** 2
    if dq <= 0:
        g = (g_lo + a) / 2
        dq = (1 - a) ** 2 - (a - g) ** 2
    t = draw(S.unit())
    d = draw(S.positive(-6, 6))
    return {"alpha": a, "gamma": g, "beta": t * dq / (4 * d), "delta": d}


def num(b: Any, v: Any) -> Any:
    return b.num(v)


# ---- matrices over a number backend (the recursions themselves are in oracles.numerics.recursions) ----------
def mat(b: Any, rows: Any) -> Any:
    """Backend matrix from nested lists of exact numbers."""
    return b.matrix([[b.num(v) for v in r] for r in rows])


def hyp_failure(b: Any, hyps: Any, env: dict[str, Any]) -> str | None:
    """Name of the first hypothesis that does not certainly hold at ``env`` (backend numbers)."""
    from theorems.engine.numeric import hypothesis_status
    from theorems.engine.symbolic import compile_expr, margin_of

    for name, h in hyps:
        m, t, _, _ = margin_of(h)
        if not hypothesis_status(compile_expr(m)(b, env), t):
            return name
    return None


def within(b: Any, lo: Any, hi: Any, A: Any) -> bool:
    """lo I <= A <= hi I decided rigorously (undecidable balls raise, so precision is raised)."""
    from theorems.engine.numeric import hypothesis_status

    ok_lo = True if lo is None else hypothesis_status(lam_min(A, exact=False) - lo, ">=0")
    ok_hi = True if hi is None else hypothesis_status(hi - lam_max(A, exact=False), ">=0")
    return ok_lo and ok_hi


def value(b: Any, expr: sp.Expr, env: dict[str, Any]) -> Any:
    from theorems.engine.symbolic import compile_expr

    return compile_expr(expr)(b, env)


def arb_upper(xb: flint.arb) -> Fraction:
    m, e = xb.upper().mid().man_exp()
    return Fraction(int(m)) * (Fraction(2) ** int(e))


def sigma_bounds_rational(g: Fraction, be: Fraction, d: Fraction, a: Fraction) -> tuple[Fraction, Fraction]:
    """Rationals (lo, hi) with sigma(alpha) <= lo <= hi <= sigma(0), for drawing P0 in (3.16)."""
    with flint.ctx.workprec(256):

        def q(v: Fraction) -> flint.arb:
            return flint.arb(to_fmpq(v))

        def sig(aa: Fraction) -> flint.arb:
            r = (g - 1 - aa) ** 2 + 4 * be * d
            return (q(g - 1 - aa) + q(r).sqrt()) / (2 * q(d))

        return arb_upper(sig(a)), arb_lower(sig(Fraction(0)))


# ---- declared hypotheses (claim(hypotheses=...)): the printed hypotheses as predicates ----------------
def declared(pairs: Any, *, relations: Any = ()) -> tuple[Any, ...]:
    """:class:`~theorems.engine.claims.Hypothesis` objects from named sympy relations, e.g.
    ``declared(MRLS_HA)``: each is decided on the inputs named by its free symbols (Arb balls or exact
    rationals), so the fuzzer draws inside them and ``ltf replay`` refuses a witness outside them.
    ``relations`` restricts them to the named relations of the claim (all of them when empty)."""
    from theorems.engine.claims import Hypothesis, Measure
    from theorems.engine.symbolic import compile_expr, margin_of

    out = []
    for name, h in pairs:
        m, t, _, _ = margin_of(h)
        f = compile_expr(m)
        keys = sorted(s.name for s in h.free_symbols)

        def fn(b: Any, inputs: Any, f: Any = f, t: str = t, keys: list[str] = keys) -> Any:
            return Measure(margin=f(b, {k: b.num(inputs[k]) for k in keys}), test=t)

        out.append(Hypothesis(name, sp.sstr(h), fn, tuple(relations)))
    return tuple(out)


def band_hypothesis(
    name: str,
    text: str,
    key: str,
    lo: sp.Expr | None,
    hi: sp.Expr | None,
    *,
    params: tuple[str, ...] = ("alpha", "gamma", "beta", "delta"),
    relations: Any = (),
) -> Any:
    """A hypothesis ``lo I <= inputs[key] <= hi I`` on a symmetric matrix (``lo``/``hi`` sympy
    expressions in ``params``, or ``None``: ``lo = None`` with ``hi = None`` is positive
    semidefiniteness, ``lo = 0``), decided with rigorous eigenvalue enclosures."""
    from oracles.numerics.exact import NotSymmetricError, symmetric_rows
    from theorems.engine.claims import Hypothesis
    from theorems.engine.numeric import hypothesis_status

    def fn(b: Any, inputs: Any) -> bool:
        if not symmetric_rows(inputs[key]):  # symmetry, exactly, before definiteness
            raise NotSymmetricError(f"{key} is not symmetric")
        env = {k: b.num(inputs[k]) for k in params if k in inputs}
        A = mat(b, inputs[key])
        ms = []
        if lo is not None or hi is None:
            ms.append(lam_min(A, exact=False) - (value(b, lo, env) if lo is not None else 0))
        if hi is not None:
            ms.append(value(b, hi, env) - lam_max(A, exact=False))
        return all(hypothesis_status(m, ">=0") for m in ms)  # an undecided ball raises: precision goes up

    return Hypothesis(name, text, fn, tuple(relations))


def positive_entries(name: str, key: str, *, relations: Any = ()) -> Any:
    """A hypothesis: every number of the list ``inputs[key]`` is positive (eps_k > 0)."""
    from theorems.engine.claims import Hypothesis

    def fn(b: Any, inputs: Any) -> bool:
        v = inputs[key]
        return all(Fraction(x) > 0 for x in (v if isinstance(v, list | tuple) else [v]))

    return Hypothesis(name, f"{key} > 0", fn, tuple(relations))


def pd_hypothesis(name: str, key: str, *, relations: Any = ()) -> Any:
    """A hypothesis: the symmetric matrix ``inputs[key]`` is positive definite (rigorous enclosure of its
    smallest eigenvalue; an undecided ball raises, so the precision goes up)."""
    from oracles.numerics.exact import NotSymmetricError, symmetric_rows
    from theorems.engine.claims import Hypothesis
    from theorems.engine.numeric import hypothesis_status

    def fn(b: Any, inputs: Any) -> bool:
        if not symmetric_rows(inputs[key]):  # symmetry, exactly, before definiteness
            raise NotSymmetricError(f"{key} is not symmetric")
        return hypothesis_status(lam_min(mat(b, inputs[key]), exact=False), ">0")

    return Hypothesis(name, f"{key} positive definite", fn, tuple(relations))
