"""``ch4.consistency``, section 4.6 (Theorem 6 and its proof in :mod:`.thm6`): the consistency corollary (i => ii => iii), Corollary 4.2 (i)-(iii) with
(4.26) and the limit displayed in its proof, and the remark that the converse of (i) fails.

Asymptotic statements are decided by exact limits of closed forms on families of forgetting rates
whose sums have closed forms (constant gamma, beta_k = 1 + 1/k, and a convergent product
rho_k = R - (R - 1) 2^{-(k+1)}): the closed forms are checked against the direct sums at small
indices in every evaluation, and their limits (rational functions of X = x^j, or of j) are
computed by sympy.  Consistency of a family is decided on scalar data phi_k = 1 (persistent with
window N, alpha = beta = N + 1) through the exact limit of var(theta_k) (Lemma 4), and sampled by
Monte Carlo on the given cyclic data.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import numpy as np
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.evidence import Evidence
from theorems.engine.sources import Computed, Fuzzed, Given, instance, prove_and_fuzz, reduction, rel
from theorems.engine.symbolic import Statement
from theorems.maths.limits import exact_value, rational_limit, to_fmpq
from theorems.thesis.common.consistency import float_problem, mc_errors, tail_evidence
from theorems.thesis.common.problems import Q, fq, given_data, guarded, problem, q_l, q_u, rho_seq, s_l, s_u, xi
from theorems.thesis.common.rls_hypotheses import NOISE_V, NOISE_V_PD, WINDOW_DEF3, noise_variances, on

SEC = {"chapter": 4, "section": "4.6"}
COR1 = {**SEC, "label": "Corollary 4.1 (consistency)"}
COR2 = {**SEC, "label": "Corollary 4.2"}
Xs, js, ks = sp.Symbol("X", positive=True), sp.Symbol("j", positive=True), sp.Symbol("k", positive=True)
Zs, Ws = sp.Symbol("Z", positive=True), sp.Symbol("W", positive=True)  # z^j and 2^{-(k+1)}, -> 0
FAMILIES = ("crf", "rls", "harmonic", "convergent")


# ---- families and their closed forms ---------------------------------------------------------------------------------
def rho_t(fam: str, q: Mapping[str, sp.Expr], t: int) -> sp.Expr:
    """rho_t of the family (exact)."""
    if fam == "crf":
        return q["gamma"] ** (t + 1)
    if fam == "rls":
        return sp.Integer(1)
    if fam == "harmonic":  # beta_0 = 1, beta_k = 1 + 1/k
        return sp.Integer(t + 1)
    return q["R"] - (q["R"] - 1) * sp.Rational(1, 2) ** (t + 1)


def sums_closed(fam: str, q: Mapping[str, sp.Expr], N: int) -> tuple[dict[str, sp.Expr], sp.Symbol, Any]:
    """Closed forms of s_{l,j}, s_{u,j}, q_{l,j}, q_{u,j} in a variable v -> oo, and j -> v."""
    if fam == "crf":
        g = q["gamma"]
        x = g ** (N + 1)
        X = Xs  # X = x^j
        out = {
            "s_l": g * (X - 1) / (x - 1),
            "s_u": x * (x * X - 1) / (x - 1),
            "q_l": g**2 * (X**2 - 1) / (x**2 - 1),
            "q_u": x**2 * (x**2 * X**2 - 1) / (x**2 - 1),
        }
        return out, X, lambda j: x**j
    j = js
    if fam == "rls":
        out = {"s_l": j, "s_u": j + 1, "q_l": j, "q_u": j + 1}
    elif fam == "harmonic":
        M = N + 1
        out = {
            "s_l": M * j * (j - 1) / 2 + j,
            "s_u": M * (j + 1) * (j + 2) / 2,
            "q_l": sum_sq_linear(M, 1, j),
            "q_u": M**2 * (j + 1) * (j + 2) * (2 * j + 3) / 6,
        }
    else:
        R = q["R"]
        z = sp.Rational(1, 2) ** (N + 1)
        Z = Zs  # Z = z^j -> 0
        out = {
            "s_l": R * j - (R - 1) * sp.Rational(1, 2) * (1 - Z) / (1 - z),
            "s_u": R * (j + 1) - (R - 1) * z * (1 - z * Z) / (1 - z),
            "q_l": R**2 * j
            - 2 * R * (R - 1) * sp.Rational(1, 2) * (1 - Z) / (1 - z)
            + (R - 1) ** 2 * sp.Rational(1, 4) * (1 - Z**2) / (1 - z**2),
            "q_u": R**2 * (j + 1)
            - 2 * R * (R - 1) * z * (1 - z * Z) / (1 - z)
            + (R - 1) ** 2 * z**2 * (1 - z**2 * Z**2) / (1 - z**2),
        }
    if fam == "convergent":
        zz = sp.Rational(1, 2) ** (N + 1)
        return out, j, lambda jj: {js: jj, Zs: zz**jj}
    return out, j, lambda jj: jj


def sum_sq_linear(M: int, c: int, j: sp.Expr) -> sp.Expr:
    """sum_{i=0}^{j-1} (M i + c)^2 in closed form."""
    return M**2 * (j - 1) * j * (2 * j - 1) / 6 + 2 * M * c * j * (j - 1) / 2 + c**2 * j


def check_sums(
    fam: str, q: Mapping[str, sp.Expr], N: int, closed: dict[str, sp.Expr], var: sp.Symbol, to_var: Any
) -> None:
    """Compare the closed forms with the direct sums for j = 1..4 (exactly); raise on a mismatch."""
    for jj in range(1, 5):
        direct = {
            "s_l": sum(rho_t(fam, q, i * (N + 1)) for i in range(jj)),
            "s_u": sum(rho_t(fam, q, i * (N + 1) + N) for i in range(jj + 1)),
            "q_l": sum(rho_t(fam, q, i * (N + 1)) ** 2 for i in range(jj)),
            "q_u": sum(rho_t(fam, q, i * (N + 1) + N) ** 2 for i in range(jj + 1)),
        }
        sub = to_var(jj)
        sub = sub if isinstance(sub, dict) else {var: sub}
        for name, val in direct.items():
            if sp.simplify(closed[name].subs(sub) - val) != 0:  # exact rationals
                raise AssertionError(f"closed form of {name} wrong for {fam} at j = {jj}")


def var_closed(fam: str, q: Mapping[str, sp.Expr], p0: sp.Expr, v: sp.Expr) -> tuple[sp.Expr, sp.Symbol, Any]:
    """var(theta_{k+1}) for scalar phi_k = 1: (1/p0 + S1)^{-2} (1/p0 + v S2), S1 = sum_{i<=k} rho_i, S2 = sum rho_i^2."""
    if fam == "crf":
        g = q["gamma"]
        Y = Xs  # Y = gamma^{k+1}
        S1, S2, var, to = g * (Y - 1) / (g - 1), g**2 * (Y**2 - 1) / (g**2 - 1), Y, (lambda k: g ** (k + 1))
    elif fam == "rls":
        S1, S2, var, to = ks + 1, ks + 1, ks, (lambda k: k)
    elif fam == "harmonic":
        S1, S2, var, to = (ks + 1) * (ks + 2) / 2, (ks + 1) * (ks + 2) * (2 * ks + 3) / 6, ks, (lambda k: k)
    else:
        R = q["R"]
        w = Ws  # 2^{-(k+1)} -> 0
        S1 = R * (ks + 1) - (R - 1) * (1 - w)
        S2 = R**2 * (ks + 1) - 2 * R * (R - 1) * (1 - w) + (R - 1) ** 2 * (1 - w**2) / 3
        var, to = ks, (lambda k: {ks: k, Ws: sp.Rational(1, 2) ** (k + 1)})
    expr = (1 / p0 + v * S2) / (1 / p0 + S1) ** 2
    for kk in range(0, 4):  # against the direct sums
        d1 = sum(rho_t(fam, q, i) for i in range(kk + 1))
        d2 = sum(rho_t(fam, q, i) ** 2 for i in range(kk + 1))
        direct = (1 / p0 + v * d2) / (1 / p0 + d1) ** 2
        sub = to(kk)
        sub = sub if isinstance(sub, dict) else {var: sub}
        if sp.simplify(expr.subs(sub) - direct) != 0:  # exact rationals
            raise AssertionError(f"closed form of var wrong for {fam} at k = {kk}")
    return expr, var, to


def noise_entering(inputs: Mapping[str, Any]) -> Fraction:
    """The variance of the noise that enters theta_k: V_11 (the data phi_k = 1 for p = 1, phi_k = [1 0]^T in
    R^{2 x 1} for p = 2, so phi_k^T V phi_k = V_11)."""
    return Fraction(inputs["V"][0][0])


def family_limits(inputs: Mapping[str, Any]) -> dict[str, sp.Expr]:
    """Exact i) limsup q_u/s_l^2, iii) liminf q_l/s_u^2 and lim var(theta_k) of a family on the data
    phi_k = 1 (p = 1) or phi_k = [1 0]^T (p = 2)."""
    fam = FAMILIES[int(Fraction(inputs["family"]))]
    par = Fraction(inputs["gamma"]) if fam == "crf" else Fraction(inputs["R"]) if fam == "convergent" else None
    i_val, iii_val = _sum_limits(fam, par, int(Fraction(inputs["N"])))
    v = _var_limit(fam, par, Fraction(inputs["p0"]), noise_entering(inputs))
    return {"family": fam, "i": i_val, "iii": iii_val, "var": v}


def _q_of(fam: str, par: Fraction | None) -> dict[str, sp.Expr]:
    if par is None:
        return {}
    return {"gamma" if fam == "crf" else "R": sp.Rational(par.numerator, par.denominator)}


@functools.lru_cache(maxsize=512)
def _sum_limits(fam: str, par: Fraction | None, N: int) -> tuple[sp.Expr, sp.Expr]:
    q = _q_of(fam, par)
    closed, var, to = sums_closed(fam, q, N)
    check_sums(fam, q, N, closed, var, to)
    return (
        rational_limit(closed["q_u"] / closed["s_l"] ** 2, var, (Zs,)),
        rational_limit(closed["q_l"] / closed["s_u"] ** 2, var, (Zs,)),
    )


@functools.lru_cache(maxsize=512)
def _var_limit(fam: str, par: Fraction | None, p0: Fraction, v: Fraction) -> sp.Expr:
    q = _q_of(fam, par)
    ve, vv, _ = var_closed(fam, q, sp.Rational(p0.numerator, p0.denominator), sp.Rational(v.numerator, v.denominator))
    return rational_limit(ve, vv, (Ws,))


def _fam_outside(inputs: Mapping[str, Any], need_v_positive: bool) -> str | None:
    fam = FAMILIES[int(Fraction(inputs["family"]))]
    if fam == "crf" and not Fraction(inputs["gamma"]) > 1:
        return "gamma > 1"
    if fam == "convergent" and not Fraction(inputs["R"]) > 1:
        return "R > 1"
    if Fraction(inputs["p0"]) <= 0:
        return "P_0 > 0"
    V = inputs["V"]
    if len(V) not in (1, 2) or any(len(r) != len(V) for r in V):
        return "V 1 x 1 or 2 x 2 (the families' data have p = 1 or 2)"
    if need_v_positive and not noise_entering(inputs) > 0:
        return "lambda_min(V) > 0"
    return None


@hypothesis(
    "family data",
    "Theorem 6 on the families' data: phi_k = 1 (p = 1) or [1 0]^T (p = 2), persistent with window N >= 1 and "
    "alpha = beta = N + 1 (Definitions 3 and 4); P_0 = p0 > 0; beta_k >= 1 (constant gamma >= 1, beta_0 = 1 and "
    "1 + 1/k, or the increasing rho_k = R - (R - 1) 2^{-(k+1)} with R > 1)",
)
def FAMILY_DATA(b: Any, inputs: Mapping[str, Any]) -> bool:
    fam = FAMILIES[int(Fraction(inputs["family"]))]
    N = Fraction(inputs["N"])
    ok = N.denominator == 1 and N >= 1 and Fraction(inputs["p0"]) > 0
    if fam == "crf":
        ok = ok and Fraction(inputs["gamma"]) >= 1
    if fam == "convergent":
        ok = ok and Fraction(inputs["R"]) > 1
    return ok


def _q(x: sp.Expr) -> flint.fmpq:
    return to_fmpq(sp.simplify(x))


def _implication(which: str, need_v_positive: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        o = _fam_outside(inputs, need_v_positive)
        if o:
            return Measure(outside=o)
        L = family_limits(inputs)
        qty = {k: sp.sstr(v) for k, v in L.items()}
        if which == "i=>ii":  # i) holds => var -> 0
            m = -_q(L["var"]) if L["i"] == 0 else Q(1)
        elif which == "ii=>iii":  # var -> 0 (consistent, Lemma 4) => iii) liminf q_l/s_u^2 = 0
            m = -_q(L["iii"]) if L["var"] == 0 else Q(1)
        elif which == "not-consistent":  # gamma > 1 => not consistent: lim var > 0
            return Measure(margin=_q(L["var"]), test=">0", quantities=qty)
        else:  # "consistent": lim var = 0
            return Measure(margin=_q(L["var"]), test="==0", quantities=qty)
        return Measure(margin=m, test=">=0", quantities=qty)

    return fn


_GAMMAS = st.one_of(
    st.sampled_from([Fraction(2), Fraction(3, 2), Fraction(11, 10), Fraction(21, 20), 1 + Fraction(1, 2**20)]),
    S.interval(1, 4),
)
_RS = st.one_of(st.sampled_from([Fraction(2), Fraction(3, 2), Fraction(5)]), S.interval(1, 10))


_V_ENTER = st.sampled_from([Fraction(1, 20), Fraction(1), Fraction(1, 1000), Fraction(10) ** 6, Fraction(1, 10**6)])


@st.composite
def _variance(draw: Any, definite: bool) -> list[list[Fraction]]:
    """V for the families: p = 1 (V = v > 0) or p = 2: positive definite (ill-conditioned), or -- unless ``definite``
    -- singular but nonzero, the noise entering theta_k (V_11 > 0) or not (V = diag(0, w), rank one [0 0; 0 w])."""
    if draw(st.booleans()):
        return [[draw(_V_ENTER)]]
    if definite:
        return draw(noise_variances(2, definite=True))
    kind = draw(st.sampled_from(["spd", "singular-entering", "singular-not-entering"]))
    if kind == "spd":
        return draw(noise_variances(2, definite=True))
    v = draw(_V_ENTER)
    if kind == "singular-entering":  # rank one v [1 c; c c^2]
        c = draw(st.sampled_from([Fraction(0), Fraction(1), Fraction(-2), Fraction(1, 3)]))
        return [[v, v * c], [v * c, v * c * c]]
    return [[Fraction(0), Fraction(0)], [Fraction(0), v]]


@st.composite
def _families(draw: Any, fams: tuple[str, ...] = FAMILIES, singular: bool = True) -> dict[str, Any]:
    """A family of forgetting rates with its data, and the noise variance V (``singular``: singular V != 0 allowed,
    whose noise may not enter theta_k; else V positive definite)."""
    fam = draw(st.sampled_from(fams))
    out: dict[str, Any] = {
        "family": FAMILIES.index(fam),
        "N": draw(st.integers(1, 3)),
        "p0": draw(st.sampled_from([Fraction(1), Fraction(1, 10), Fraction(100)])),
        "V": draw(_variance(not singular)),
        # mostly a few values (exact limits are cached across claims), sometimes anywhere in the interval
        "gamma": draw(_GAMMAS),
        "R": draw(_RS),
    }
    return out


FAM_ALL = _families()
FAM_V = _families(singular=False)
TRUST = (
    "exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational "
    "functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct "
    "sums at small indices"
)


def _rel(name: str, text: str, which: str, vpos: bool) -> Relation:
    return Relation(name, text, _implication(which, vpos), trust=TRUST)


R_I_II = _rel("i=>ii", "i) limsup q_u/s_l^2 = 0 => ii) lim var(theta_k) = 0 (consistent by Lemma 4)", "i=>ii", False)
R_II_III = _rel(
    "ii=>iii", "ii) lim var(theta_k) = 0 => iii) liminf q_l/s_u^2 = 0 (V in N^p, V != 0, as printed)", "ii=>iii", False
)
R_II_III_V = _rel("ii=>iii(V>0)", "ii) => iii) with lambda_min(V) > 0", "ii=>iii", True)
R_I_II_V = _rel("i=>ii(V>0)", "i) => ii) with lambda_min(V) > 0", "i=>ii", True)

# the implication structure, decided by z3: (4.22)-(4.23) with Lemma 4
c1, c2, Xv, Yv, Lv, Uv = sp.symbols("c1 c2 X Y L U", real=True)
BASE_H = (
    ("c2 = beta lambda_max(V)/alpha^2 >= 0", c2 >= 0),
    ("X = liminf q_l/s_u^2 >= 0", Xv >= 0),
    ("Y = limsup q_u/s_l^2 >= 0", Yv >= 0),
    ("L = liminf lambda_min(var) >= 0", Lv >= 0),
    ("(4.22) c1 X <= L", c1 * Xv <= Lv),
    ("L <= U", Lv <= Uv),
    ("(4.23) U <= c2 Y", Uv <= c2 * Yv),
)
IMPL_I = Statement(
    "i=>ii-structure",
    "(4.22)-(4.23): Y = 0 => U <= 0, i.e. U = 0 (Lemma 4: consistent iff U = 0)",
    (c1, c2, Xv, Yv, Lv, Uv),
    (*BASE_H, ("c1 >= 0", c1 >= 0), ("i) Y = 0", sp.Eq(Yv, 0))),
    rel(Uv, "<=", 0),
)
IMPL_II = Statement(
    "ii=>iii-structure",
    "(4.22)-(4.23): U = 0 => X <= 0, i.e. X = 0, given c1 = alpha lambda_min(V)/beta^2 > 0",
    (c1, c2, Xv, Yv, Lv, Uv),
    (*BASE_H, ("c1 > 0 (lambda_min(V) > 0)", c1 > 0), ("ii) U = 0", sp.Eq(Uv, 0))),
    rel(Xv, "<=", 0),
)


def _struct_inputs(which: str) -> Any:
    """Points satisfying the hypotheses (the equalities Y = 0 resp. U = 0 pin most coordinates)."""

    @st.composite
    def build(draw: Any) -> dict[str, Fraction]:
        c2_ = draw(S.positive(-3, 3))
        if which == "i":
            c = draw(st.one_of(st.just(Fraction(0)), S.positive(-3, 3)))
            X = draw(S.unit(closed=True)) if c == 0 else Fraction(0)
            return {"c1": c, "c2": c2_, "X": X, "Y": Fraction(0), "L": Fraction(0), "U": Fraction(0)}
        c = draw(S.positive(-3, 3))
        Y = draw(st.one_of(st.just(Fraction(0)), S.unit(closed=True)))
        return {"c1": c, "c2": c2_, "X": Fraction(0), "Y": Y, "L": Fraction(0), "U": Fraction(0)}

    return build()


FAM_HYP = [FAMILY_DATA, NOISE_V]
SINGULAR_WITNESS = {"family": 0, "gamma": 2, "N": 1, "p0": 1, "V": [[0, 0], [0, 1]], "R": 2}


claim(
    "ch4.consistency.cor41", **COR1, equations=("(4.22)", "(4.23)"), kind="corollary", form="statement",
    statement="Under the notation and assumptions of Theorem 6, consider i) limsup q_{u,xi}/s_{l,xi}^2 = 0; ii) "
    "(theta_k) is consistent; iii) liminf q_{l,xi}/s_{u,xi}^2 = 0. Then i) => ii) => iii).",
    reading="Theorem 6 allows any stationary variance V in N^p (a degenerate Gaussian for singular V); V = 0 is "
    "excluded (ch4.consistency hypotheses).  The implications are decided on families with closed forms on the data "
    "phi_k = 1 (p = 1) or [1 0]^T (p = 2), consistency by the exact limit of var(theta_k) (Lemma 4).",
    uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"), hypotheses=FAM_HYP,
    checks=[
        Given(
            R_II_III,
            SINGULAR_WITNESS,
            "constant gamma = 2, phi_k = [1 0]^T, N = 1, P_0 = 1, V = diag(0, 1) (singular, nonzero)",
            instance=False,
        ),
        Fuzzed(R_I_II, FAM_ALL, examples=8),
        Fuzzed(R_II_III, FAM_ALL, examples=8),
    ],
    title="The consistency corollary i) => ii) => iii).",
    notes="""Exact limits on the families (constant gamma > 1 and = 1, 1 + 1/k, a convergent product) with V positive definite (ill-conditioned, tiny, huge) and singular but nonzero, on the data phi_k = 1 or [1 0]^T.

    ii) => iii) needs lambda_min(V) > 0: with a singular V != 0 whose noise never enters the estimate (V = diag(0, 1) with phi_k = [1 0]^T: phi_k^T V phi_k = 0), var(theta_k) = H_{0,k} -> 0 for every beta_k >= 1 (Theorem 4), so CRF with gamma > 1 is consistent while liminf q_l/s_u^2 = gamma^{-(4N+2)}(gamma^{N+1} - 1)/(gamma^{N+1} + 1) > 0.  The proof divides (4.22) by alpha lambda_min(V)/beta^2.  (V = 0, excluded here, fails the same way.)""",
)


def check_cor41_i_implies_ii(ctx: Any) -> Any:
    """(a) exact limits on the families with V positive definite and singular but nonzero; (b) z3: i) => ii) follows from (4.23) and Lemma 4 as real arithmetic (a reduction)."""
    for e in prove_and_fuzz(ctx, IMPL_I, _struct_inputs("i"), try_exact=True):
        yield reduction(e, "the implication as real arithmetic on (4.23)") if e.method == "decision" else e


claim(
    "ch4.consistency.cor41.i-implies-ii", **COR1, equations=("(4.22)", "(4.23)"), kind="corollary",
    form="statement",
    statement="Under the notation and assumptions of Theorem 6: i) limsup q_{u,xi}/s_{l,xi}^2 = 0 implies ii) "
    "(theta_k) is consistent [the first implication of the corollary; its proof: lim lambda_max(var theta_k) = 0 by "
    "(4.23), then Lemma 4].",
    reading="As for ch4.consistency.cor41: the implication on its own, which Corollary 4.2 i) and ii) use.",
    uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"), hypotheses=on(FAM_HYP, R_I_II),
    relations=[IMPL_I.relation()],
    checks=[Fuzzed(R_I_II, FAM_ALL, examples=8), Computed(check_cor41_i_implies_ii, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; z3")],
    title="The first implication of the consistency corollary, i) => ii).",
)


def check_cor41_corrected(ctx: Any) -> Any:
    """(a) exact limits on the families with V > 0; (b) z3: the implications follow from (4.22)-(4.23) and Lemma 4 as real arithmetic, ii) => iii) exactly when alpha lambda_min(V)/beta^2 > 0."""
    for stmt, which in ((IMPL_I, "i"), (IMPL_II, "ii")):
        for e in prove_and_fuzz(ctx, stmt, _struct_inputs(which), try_exact=True):
            yield reduction(e, "the implications as real arithmetic on (4.22)-(4.23)") if e.method == "decision" else e


claim(
    "ch4.consistency.cor41.corrected", **COR1, equations=("(4.22)", "(4.23)"), kind="corollary", form="statement",
    statement="Corrected: with V positive definite (lambda_min(V) > 0), i) => ii) => iii).",
    corrects="ch4.consistency.cor41", uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"),
    relations=[IMPL_I.relation(), IMPL_II.relation()],
    hypotheses=[*on([FAMILY_DATA, NOISE_V_PD], R_I_II_V, R_II_III_V)],
    checks=[Fuzzed(R_I_II_V, FAM_V, examples=8), Fuzzed(R_II_III_V, FAM_V, examples=8), Computed(check_cor41_corrected, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; z3")],
    title="The corollary with a nondegenerate noise.",
)


# ---- Corollary 4.2 (i): (4.26) -----------------------------------------------------------------------------------------
def _rho_conv(R: Fraction, decay: str, e: int, t: int) -> flint.fmpq:
    h = Fraction(1, (t + 2) ** e) if decay == "power" else Fraction(1, 2 ** (e * (t + 1)))
    v = R - (R - 1) * h
    return flint.fmpq(v.numerator, v.denominator)


def _eq426(corrected: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        R = Fraction(inputs["R"])
        decay = ("power", "geometric")[int(Fraction(inputs["decay"]))]
        e, N = int(Fraction(inputs["e"])), int(Fraction(inputs["N"]))
        eps = Fraction(inputs["eps"])
        if not R > 1 or not 0 < eps < R:
            return Measure(outside="R > 1 (product rho = R), 0 < eps < rho")
        Rq, eq = fq(R), fq(eps)
        # K: the smallest index with rho - eps < rho_i (< rho + eps) for all i >= K (rho_i increases to R)
        K = 0
        while not Rq - eq < _rho_conv(R, decay, e, K):
            K += 1
            if K > 400:
                return Measure(outside="K <= 400 (eps not too small for the horizon)")
        k_eps = 1
        while xi(k_eps, N) * (N + 1) < K:
            k_eps += 1
        xe = xi(k_eps, N)
        rho = [_rho_conv(R, decay, e, t) for t in range((xe + 8) * (N + 1) + N + 1)]
        B_e = sum((rho[i * (N + 1) + N] ** 2 for i in range(xe + 1)), Q(0))
        C_e = sum((rho[i * (N + 1)] for i in range(xe + 1)), Q(0))
        items = []
        for k in range(k_eps + 1, (xe + 6) * (N + 1)):
            x = xi(k, N)
            lhs = q_u(x, rho, N) / s_l(x, rho, N) ** 2 if x >= 1 else None
            if lhs is None:
                continue
            if corrected:
                if x < xe + 1:
                    continue
                num = B_e + (Rq + eq) ** 2 * (x - xe)
            else:
                num = B_e + (Rq + eq) ** 2 * (x - xe - 1)
            den = C_e + (Rq - eq) * (x - xe - 1)
            if den <= 0:
                items.append((Q(-1), lhs, Q(0), {"k": k, "note": "denominator <= 0"}))
                continue
            rhs = num / den**2
            items.append((rhs - lhs, lhs, rhs, {"k": k, "xi": x, "xi_eps": xe}))
        from theorems.thesis.common.problems import worst

        m = worst(items)
        return Measure(margin=m.margin, test=m.test, quantities={**m.quantities, "K": K, "k_eps": k_eps}, scale=m.scale)

    return fn


E426_IN = st.fixed_dictionaries(
    {
        "R": st.one_of(st.just(Fraction(2)), S.interval(1, 10)),
        "decay": st.integers(0, 1),
        "e": st.integers(1, 3),
        "N": st.integers(1, 3),
        "eps": st.sampled_from([Fraction(1, 2), Fraction(1, 4), Fraction(1, 10), Fraction(1, 100)]),
    }
)
R_426 = Relation(
    "4.26",
    "for k > k_eps: q_{u,xi}/s_{l,xi}^2 <= (B_eps + (rho + eps)^2 (xi - xi_eps - 1)) / (C_eps + (rho - eps)(xi - "
    "xi_eps - 1))^2 (4.26), rho_k = R - (R - 1) h_k increasing to the product R",
    _eq426(False),
    trust="exact rational arithmetic",
)
R_426C = Relation(
    "4.26-corrected",
    "for xi(k, N) >= xi_eps + 1: q_{u,xi}/s_{l,xi}^2 <= (B_eps + (rho + eps)^2 (xi - xi_eps)) / (C_eps + (rho - eps)"
    "(xi - xi_eps - 1))^2",
    _eq426(True),
    trust="exact rational arithmetic",
)
R_CONS = _rel("family-consistent", "lim var(theta_k) = 0 (consistency by Lemma 4)", "consistent", False)
R_NOTC = _rel("gamma>1-not-consistent", "gamma > 1: lim var(theta_k) > 0 (not consistent)", "not-consistent", False)
R_NOTC_V = _rel("gamma>1-not-consistent(V>0)", "gamma > 1, V > 0: lim var(theta_k) > 0", "not-consistent", True)


def _i_zero(b: Any, inputs: Mapping[str, Any]) -> Measure:
    o = _fam_outside(inputs, False)
    if o:
        return Measure(outside=o)
    L = family_limits(inputs)
    return Measure(margin=_q(L["i"]), test="==0", quantities={k: sp.sstr(v) for k, v in L.items()})


R_I0 = Relation(
    "i)-holds", "limsup q_{u,xi}/s_{l,xi}^2 = 0 (statement i) of the consistency corollary)", _i_zero, trust=TRUST
)


def _mc(
    ctx: Any,
    betas: list[Fraction],
    *,
    expect: str,
    what: str,
    statement: str,
    K: int,
    eps: float | None,
    n_scalar: bool = False,
):
    B = ctx.budget.scaled(1000, 5000, 20000)
    if n_scalar:
        phis = np.ones((K, 1, 1))
        theta, theta0, P0 = np.array([1.0]), np.array([0.0]), np.eye(1)
    else:
        pr = problem(given_data(K, "rls"), noise_free=True)
        fp = float_problem(pr)
        phis, theta, theta0, P0 = fp["phis"], fp["theta"], fp["theta0"], fp["P0"]
    bf = np.array([float(b) for b in betas[:K]])
    errs = mc_errors(
        phis, bf, theta, theta0, P0, np.array([[0.05]]), (K // 8, K), B, ctx.rng(statement), random_theta0=True
    )
    return tail_evidence(
        errs,
        eps,
        expect=expect,
        early=K // 8,
        late=K,
        confidence=0.95,
        statement=statement,
        what=what,
        delta=0.05 if expect == "vanishing" else 0.2,
    )


def _conv_betas(K: int) -> list[Fraction]:
    rho = [Fraction(1)] + [Fraction(2) - Fraction(1, 2 ** (t + 1)) for t in range(K)]
    return [rho[i + 1] / rho[i] for i in range(K)]


FAM_CONV = _families(fams=("convergent",))


def check_cor42_i(ctx: Any) -> Any:
    """Exact limits on the convergent family (R drawn up to 10, V positive definite and singular but nonzero); Monte Carlo tail probabilities at two horizons with Wilson intervals (95% family-wise)."""
    K = ctx.budget.scaled(800, 3000, 10000)
    yield _mc(
        ctx,
        _conv_betas(K),
        expect="vanishing",
        what=f"VRF with rho_k = 2 - 2^{{-(k+1)}} (product 2) on the given cyclic data, V = 0.05, {K} steps",
        statement="cor42-i-montecarlo",
        K=K,
        eps=None,
    )


claim(
    "ch4.consistency.cor42-i", **COR2, equations=("(4.26)",), kind="corollary", form="asymptotic",
    statement="Under the notation and assumptions of Theorem 6: i) assume that prod_{k>=0} beta_k is finite. Then "
    "(theta_k) is consistent.",
    reading="Decided on the convergent family rho_k = R - (R - 1) 2^{-(k+1)}: statement i) of the corollary above "
    "(exact limit), consistency (exact limit of var(theta_k), scalar data) and Monte Carlo on the given data.",
    uses=("ch4.consistency.cor41.i-implies-ii", "ch4.consistency.cor42-i.proof"), hypotheses=FAM_HYP,
    checks=[Fuzzed(R_I0, FAM_CONV, examples=4), Fuzzed(R_CONS, FAM_CONV, examples=4), Computed(check_cor42_i, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; Monte Carlo")],
    title="Corollary 4.2 i): a convergent product of forgetting rates is consistent.",
)


claim(
    "ch4.consistency.cor42-i.proof", **{**COR2, "label": "Corollary 4.2 (proof of i)"}, equations=("(4.26)",),
    kind="proof step", form="inequality",
    statement="Let K > 0 with rho - eps < rho_i < rho + eps for i >= K, k_eps the smallest integer with xi(k_eps, N)(N + 1) "
    ">= K, B_eps = sum_{i=0}^{xi(k_eps,N)} rho_{i(N+1)+N}^2, C_eps = sum_{i=0}^{xi(k_eps,N)} rho_{i(N+1)}. Then for all "
    "k > k_eps, q_{u,xi}/s_{l,xi}^2 <= (B_eps + (rho + eps)^2 (xi(k,N) - xi(k_eps,N) - 1)) / (C_eps + (rho - eps)"
    "(xi(k,N) - xi(k_eps,N) - 1))^2 (4.26).",
    hypotheses=[WINDOW_DEF3], checks=[Fuzzed(R_426, E426_IN, examples=12)],
    title="(4.26) in the proof of Corollary 4.2 i).",
    notes="""Exactly for k from k_eps + 1 over several windows, on convergent families rho_k = R - (R - 1) h_k with polynomial and geometric h_k (so the product R and the index K for each eps are exact).

    q_{u,xi} - B_eps has xi - xi_eps terms, each below (rho + eps)^2; (4.26) counts xi - xi_eps - 1.  It fails at the first k with xi(k, N) = xi_eps + 1 (and for k > k_eps with xi = xi_eps the denominator counts -1 terms).  The limsup argument is unaffected: with xi - xi_eps terms the bound still tends to 0.""",
)


claim(
    "ch4.consistency.cor42-i.proof.corrected", **{**COR2, "label": "Corollary 4.2 (proof of i)"},
    equations=("(4.26)",), kind="proof step", form="inequality",
    statement="Corrected: for all k with xi(k, N) >= xi(k_eps, N) + 1, q_{u,xi}/s_{l,xi}^2 <= (B_eps + (rho + eps)^2 "
    "(xi - xi_eps)) / (C_eps + (rho - eps)(xi - xi_eps - 1))^2, whose limit is 0.",
    corrects="ch4.consistency.cor42-i.proof", hypotheses=[WINDOW_DEF3],
    checks=[Fuzzed(R_426C, E426_IN, examples=12)], title="(4.26) with the right count.",
)


# ---- Corollary 4.2 (ii) ---------------------------------------------------------------------------------------------------
def _rho_harm(b: Any, inputs: Mapping[str, Any]) -> Measure:
    I = int(Fraction(inputs["I"]))
    betas = [Q(1)] + [1 + Q(1, k) for k in range(1, I + 1)]
    rho = rho_seq(betas)
    return Measure(margin=sum(((rho[i] - (i + 1)) ** 2 for i in range(I + 1)), Q(0)), test="==0")


R_RH = Relation(
    "rho_i=i+1",
    "beta_0 = 1, beta_k = 1 + 1/k: rho_i = i + 1 for i = 0..I",
    _rho_harm,
    trust="exact rational arithmetic",
)
Nsym, xsym = sp.Symbol("N", integer=True, nonnegative=True), sp.Symbol("xi", integer=True, positive=True)
isym = sp.Symbol("i", integer=True, nonnegative=True)


def _degrees(N: Any) -> tuple[int, int, sp.Expr]:
    qu = sp.summation(((isym + 1) * (N + 1)) ** 2, (isym, 0, xsym))  # rho_{i(N+1)+N} = (i+1)(N+1)
    sl = sp.summation(isym * (N + 1) + 1, (isym, 0, xsym - 1))  # rho_{i(N+1)} = i(N+1) + 1
    return (
        sp.Poly(sp.expand(qu), xsym).degree(),
        sp.Poly(sp.expand(sl**2), xsym).degree(),
        sp.limit(qu / sl**2, xsym, sp.oo),
    )


def _deg_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d1, d2, lim = _degrees(int(Fraction(inputs["N"])))
    return Measure(
        margin=Q((d1 - 3) ** 2 + (d2 - 4) ** 2) + (Q(0) if lim == 0 else Q(1)),
        test="==0",
        quantities={"deg q_u": d1, "deg s_l^2": d2, "limit": sp.sstr(lim)},
    )


R_DEG = Relation(
    "degrees-3-4",
    "rho_i = i + 1: q_{u,xi} and s_{l,xi}^2 are polynomials in xi of degree 3 and 4, and q_u/s_l^2 -> 0",
    _deg_rel,
    trust=f"sympy {sp.__version__} summation, Poly degree, limit",
)


FAM_H = _families(fams=("harmonic",))


def check_cor42_ii(ctx: Any) -> Any:
    """(a) rho_i = i + 1 exactly and by sympy's product; (b) the degrees 3 and 4 and the limit 0 (sympy, symbolic N, quick-checked at numeric N); (c) consistency by the exact limit of var(theta_k) (scalar data) and by Monte Carlo on the given data."""
    k = sp.Symbol("k", integer=True, positive=True)
    i = sp.Symbol("i", integer=True, positive=True)
    pr_ = sp.simplify(sp.product(1 + 1 / k, (k, 1, i)) - (i + 1))
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if pr_ == 0 else "inconclusive",
            f"sympy: prod_{{k=1}}^i (1 + 1/k) - (i + 1) = {pr_}, so rho_i = beta_0 prod = i + 1",
            scope="universal",
            trusts=(f"sympy {sp.__version__} product",),
            statement=R_RH.name,
        ),
        "rho_i = i + 1",
    )
    d1, d2, lim = _degrees(Nsym)
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if (d1, d2, lim) == (3, 4, 0) else "inconclusive",
            f"sympy, symbolic N: deg q_u = {d1}, deg s_l^2 = {d2}, lim q_u/s_l^2 = {lim}",
            scope="universal",
            trusts=(f"sympy {sp.__version__} summation",),
            statement=R_DEG.name,
        ),
        "the degrees and the limit",
    )
    K = ctx.budget.scaled(800, 3000, 10000)
    yield _mc(
        ctx,
        [Fraction(1)] + [1 + Fraction(1, kk) for kk in range(1, K)],
        expect="vanishing",
        what=f"VRF with beta_0 = 1, beta_k = 1 + 1/k on the given cyclic data, V = 0.05, {K} steps",
        statement="cor42-ii-montecarlo",
        K=K,
        eps=None,
    )


claim(
    "ch4.consistency.cor42-ii", **COR2, equations=("(4.4)",), kind="corollary", form="asymptotic",
    statement="ii) let beta_0 = 1 and for all k > 0, beta_k = 1 + 1/k. Then (theta_k) is consistent [proof: rho_i = "
    "i + 1, and thus q_{u,xi} and s_{l,xi}^2 are polynomials of degree three and four, respectively].",
    uses=("ch4.consistency.cor41.i-implies-ii",),
    hypotheses=[*on([WINDOW_DEF3], R_DEG), *on(FAM_HYP, R_I0, R_CONS)],
    checks=[
        Fuzzed(R_RH, st.fixed_dictionaries({"I": st.integers(0, 60)}), examples=10),
        Fuzzed(R_DEG, st.fixed_dictionaries({"N": st.integers(1, 5)}), examples=4),
        Fuzzed(R_I0, FAM_H, examples=4),
        Fuzzed(R_CONS, FAM_H, examples=4), Computed(check_cor42_ii, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; Monte Carlo")],
    title="Corollary 4.2 ii): beta_k = 1 + 1/k is consistent.",
    notes="The proof restates 'for all k >= 0, let beta_k = 1 + 1/k', which is undefined at k = 0; the statement's beta_0 = 1 is what makes rho_i = i + 1.",
)


# ---- Corollary 4.2 (iii) ----------------------------------------------------------------------------------------------------
def _crf_display(which: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = exact_value(inputs["gamma"])
        N = int(Fraction(inputs["N"]))
        if not g > 1:
            return Measure(outside="gamma > 1")
        L = family_limits({"family": 0, "gamma": inputs["gamma"], "N": N, "p0": 1, "V": [[1]]})
        x = g ** (N + 1)
        printed1 = (1 / g ** (2 * N)) * (1 - x) ** 2 / (1 - x**2)  # times lim (1 - x^{2(xi+1)})/(1 - x^{xi+1})^2 = 1
        printed2 = (1 / g ** (2 * N)) * (x - 1) / (x + 1)
        corrected = g ** (-(4 * N + 2)) * (x - 1) / (x + 1)
        target = {"line1": printed1, "line2": printed2, "corrected": corrected}[which]
        return Measure(
            margin=_q(L["iii"] - target),
            test="==0",
            quantities={"liminf q_l/s_u^2 (exact)": sp.sstr(L["iii"]), "printed": sp.sstr(target)},
        )

    return fn


CRF_IN = st.fixed_dictionaries(
    {
        "gamma": st.one_of(st.sampled_from([Fraction(2), Fraction(3, 2)]), S.interval(1, 5)),
        "N": st.integers(1, 3),
    }
)
R_D1 = Relation(
    "iii-display.line1",
    "liminf q_l/s_u^2 = (1/gamma^{2N}) (1 - gamma^{N+1})^2/(1 - gamma^{2(N+1)}) liminf (1 - gamma^{2(N+1)(xi+1)})/"
    "(1 - gamma^{(N+1)(xi+1)})^2",
    _crf_display("line1"),
    trust=TRUST,
)
R_D2 = Relation(
    "iii-display.line2",
    "... = (1/gamma^{2N}) (gamma^{N+1} - 1)/(gamma^{N+1} + 1)",
    _crf_display("line2"),
    trust=TRUST,
)
R_D3 = Relation(
    "iii-limit-corrected",
    "liminf q_l/s_u^2 = gamma^{-(4N+2)} (gamma^{N+1} - 1)/(gamma^{N+1} + 1) > 0",
    _crf_display("corrected"),
    trust=TRUST,
)


def _g1_display(b: Any, inputs: Mapping[str, Any]) -> Measure:
    N = int(Fraction(inputs["N"]))
    L = family_limits({"family": 1, "N": N, "p0": 1, "V": [[1]]})
    lim_inv = sp.limit(1 / js, js, sp.oo)
    return Measure(margin=_q(L["i"] - lim_inv), test="==0", quantities={"limsup q_u/s_l^2": sp.sstr(L["i"])})


R_G1 = Relation(
    "gamma=1-display",
    "gamma = 1: limsup q_{u,xi}/s_{l,xi}^2 = limsup xi^{-1} = 0 (as limits: q_u/s_l^2 = (xi + 1)/xi^2)",
    _g1_display,
    trust=TRUST,
)
FAM_CRF = _families(fams=("crf",))
FAM_RLS = _families(fams=("rls",))


claim(
    "ch4.consistency.cor42-iii", **COR2, equations=("(4.22)",), kind="corollary", form="statement",
    statement="iii) let gamma in [1, oo), and, for all k >= 0, let beta_k = gamma. Then (theta_k) is consistent if and "
    "only if gamma = 1 [and thus RLS with a constant, nontrivial forgetting factor is not consistent].",
    reading="Under the assumptions of Theorem 6 as printed, which allow a singular noise variance V != 0; decided by "
    "exact limits of var(theta_k) on the data phi_k = 1 (p = 1) or [1 0]^T (p = 2).",
    uses=("ch4.consistency.cor41", "ch4.consistency.cor42-iii.proof"), hypotheses=FAM_HYP,
    checks=[
        Given(
            R_NOTC,
            SINGULAR_WITNESS,
            "gamma = 2, phi_k = [1 0]^T, V = diag(0, 1) (singular, nonzero)",
            instance=False,
        ),
        Fuzzed(R_CONS, FAM_RLS, examples=4),
        Fuzzed(R_NOTC, FAM_CRF, examples=8),
    ],
    title="Corollary 4.2 iii): CRF is consistent iff lambda = 1.",
    notes="""Exact limits of var(theta_k) (closed forms) for gamma = 1 and gamma > 1, V positive definite (ill-conditioned, tiny, huge) and singular but nonzero.

    With a singular V != 0 whose noise never enters the estimate (V = diag(0, 1), phi_k = [1 0]^T) CRF with gamma > 1 is consistent: var(theta_k) = H_{0,k} -> 0 (so also without noise, V = 0, which is excluded here).  With V_11 > 0 the limit is V_11 (gamma - 1)/(gamma + 1) > 0 and the corollary holds.""",
)


def check_cor42_iii_corrected(ctx: Any) -> Any:
    """Exact limits (V > 0); Monte Carlo: for gamma = 1.05 the tail P(|theta_k - theta| >= 0.02) stays above 0.2 at two horizons (95% family-wise Wilson intervals)."""
    K = ctx.budget.scaled(800, 3000, 10000)
    yield _mc(
        ctx,
        [Fraction(21, 20)] * K,
        expect="persisting",
        what=f"CRF gamma = 1.05 (lambda = 1/1.05), phi_k = 1, V = 0.05, {K} steps",
        statement="cor42-iii-montecarlo",
        K=K,
        eps=0.02,
        n_scalar=True,
    )


claim(
    "ch4.consistency.cor42-iii.corrected", **COR2, equations=("(4.22)",), kind="corollary", form="statement",
    statement="Corrected: with V positive definite, CRF (beta_k = gamma) is consistent iff gamma = 1.",
    corrects="ch4.consistency.cor42-iii", uses=("ch4.consistency.cor41.corrected",),
    hypotheses=[FAMILY_DATA, NOISE_V_PD],
    checks=[
        Fuzzed(R_CONS, FAM_RLS, examples=4),
        Fuzzed(R_NOTC_V, _families(fams=("crf",), singular=False), examples=8), Computed(check_cor42_iii_corrected, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices; Monte Carlo")],
    title="iii) with a nondegenerate noise.",
)


claim(
    "ch4.consistency.cor42-iii.proof", **{**COR2, "label": "Corollary 4.2 (proof of iii)"}, equations=("(4.22)",),
    kind="proof step", form="limit",
    statement="gamma = 1: limsup q_u/s_l^2 = limsup xi^{-1} = 0. gamma > 1: rho_i = gamma^{i+1}, and liminf q_l/s_u^2 = "
    "(1/gamma^{2N}) ((1 - gamma^{N+1})^2/(1 - gamma^{2(N+1)})) liminf (1 - gamma^{2(N+1)(xi+1)})/(1 - gamma^{(N+1)"
    "(xi+1)})^2 = (1/gamma^{2N}) (gamma^{N+1} - 1)/(gamma^{N+1} + 1), which is positive because gamma > 1.",
    hypotheses=[WINDOW_DEF3],
    checks=[
        Fuzzed(R_G1, st.fixed_dictionaries({"N": st.integers(1, 3)}), examples=3),
        Fuzzed(R_D1, CRF_IN, examples=6),
        Fuzzed(R_D2, CRF_IN, examples=6),
    ],
    title="The limits in the proof of Corollary 4.2 iii).",
    notes="""The exact liminf (closed forms, sympy limit in X = gamma^{(N+1) xi}) against each printed expression, windows N = 1..3 (Definition 3).

    The first line is negative: (1 - x)^2/(1 - x^2) = (1 - x)/(1 + x) < 0 for x = gamma^{N+1} > 1 (the remaining liminf is 1).  The second line flips the sign and has gamma^{-2N} where the limit is gamma^{-(4N+2)} (gamma^{N+1} - 1)/(gamma^{N+1} + 1): e.g. gamma = 2, N = 0: 1/12, not 1/3.  Positive either way, so the conclusion stands.""",
)


xg, gg = sp.symbols("x gamma", positive=True)


def check_cor42_iii_proof_corrected(ctx: Any) -> Any:
    """Exact limits; sympy symbolic."""
    ql = gg**2 * (Xs**2 - 1) / (xg**2 - 1)
    su = xg * (xg * Xs - 1) / (xg - 1)
    lim = sp.limit(ql / su**2, Xs, sp.oo)
    target = gg**2 * (xg - 1) / ((xg + 1) * xg**4)  # = gamma^{-(4N+2)} (x - 1)/(x + 1) with x = gamma^{N+1}
    ok = sp.simplify(lim - target) == 0
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if ok else "inconclusive",
            f"sympy: lim_{{X -> oo}} q_l/s_u^2 = {sp.sstr(lim)} = gamma^2 (x - 1)/((x + 1) x^4), x = gamma^(N+1)",
            scope="universal",
            trusts=(f"sympy {sp.__version__} limit of a rational function of X = x^xi",),
            statement=R_D3.name,
        ),
        "the limit with gamma and x = gamma^{N+1} symbolic",
    )


claim(
    "ch4.consistency.cor42-iii.proof.corrected", **{**COR2, "label": "Corollary 4.2 (proof of iii)"},
    equations=("(4.22)",), kind="proof step", form="limit",
    statement="Corrected: for gamma > 1, liminf q_{l,xi}/s_{u,xi}^2 = gamma^{-(4N+2)} (gamma^{N+1} - 1)/(gamma^{N+1} + 1) > 0.",
    corrects="ch4.consistency.cor42-iii.proof", hypotheses=[WINDOW_DEF3],
    checks=[Fuzzed(R_D3, CRF_IN, examples=6), Computed(check_cor42_iii_proof_corrected, trust="exact limits of closed forms (theorems.maths.limits.rational_limit: degrees and leading coefficients of rational functions of X = x^j or j, with z^j -> 0 only in lower-order terms); closed forms checked against the direct sums at small indices")],
    title="The limit of the proof of iii), computed.",
)


# ---- the remark: the converse of (i) is false ---------------------------------------------------------------------------------
def check_remark_converse(ctx: Any) -> Any:
    """rho_K = K + 1 exactly (fuzzed K) and sympy's product tends to oo; the consistency is Corollary 4.2 ii)."""
    k = sp.Symbol("k", integer=True, positive=True)
    K = sp.Symbol("K", integer=True, positive=True)
    prod = sp.simplify(sp.product(1 + 1 / k, (k, 1, K)))
    lim = sp.limit(prod, K, sp.oo)
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if lim == sp.oo else "inconclusive",
            f"sympy: prod_{{k=1}}^K (1 + 1/k) = {prod} -> {lim}",
            scope="universal",
            trusts=(f"sympy {sp.__version__} product and limit",),
            statement=R_RH.name,
        ),
        "the divergence of the product",
    )


claim(
    "ch4.consistency.remark-converse", **SEC, label="remark after Corollary 4.2 (and section 4.1)", kind="remark",
    form="statement",
    statement="Corollary 4.2 shows that if prod beta_k converges, then VRF is consistent, but also that the converse is "
    "false, since prod_{k>0} (1 + 1/k) = oo [section 4.1: the forgetting law beta_k = 1 + 1/k, whose infinite product "
    "diverges, is also consistent].",
    uses=("ch4.consistency.cor42-i", "ch4.consistency.cor42-ii"),
    checks=[Fuzzed(R_RH, st.fixed_dictionaries({"I": st.integers(0, 200)}), examples=6), Computed(check_remark_converse, trust="exact rationals; sympy")],
    title="beta_k = 1 + 1/k: consistent with a divergent product.",
)


_ = (rel, instance, s_u, q_l)
