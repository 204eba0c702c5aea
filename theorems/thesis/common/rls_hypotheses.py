"""The hypotheses of chapters 2 and 4 as predicates on a relation's inputs, and the noise variances
their strategies draw.

Every claim of chapters 2 and 4 declares its hypotheses with ``claim(hypotheses=[...])`` from the
ones below, named after the thesis: the fuzzer draws inside them, and ``ltf replay`` refuses a
witness outside them.  Inputs are those of :func:`theorems.thesis.common.problems.problem`
(``P0``, ``phis``, ``N``, ``alpha``, ``betas``, ``beta_up``, ``V``, ``lam``).

Persistency is decided on finite data: ``alpha I <= sum_{i=0}^N phi_{i+j}^T phi_{i+j}`` on every
complete window ``j`` of the ``K >= N + 1`` regressors.  Such a prefix *is* the beginning of an
infinite persistent sequence with the same window and bounds: repeat its last ``N + 1`` regressors
periodically, and every later window is a rotation of the last complete one (same sum).  So a
witness on finite data is a witness on a sequence the thesis allows.

:func:`on` restricts a hypothesis to some of a claim's relations (a claim whose relations take
different inputs, e.g. a recursion and the sympy limit of its bound).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import replace
from fractions import Fraction
from functools import lru_cache
from typing import Any

from hypothesis import strategies as st

from theorems.engine.claims import Hypothesis, Relation, hypothesis

__all__ = [
    "P0_PD",
    "LAMBDA",
    "WINDOW_13",
    "PERSISTENT_13",
    "WINDOW_DEF3",
    "PERSISTENT_DEF3",
    "UPPER_BOUND",
    "BETA_POSITIVE",
    "BETA_GE_1",
    "NOISE_V",
    "NOISE_V_PD",
    "SQUARE_REGRESSOR",
    "P_EQUALS_N",
    "THEOREM1",
    "THEOREM3",
    "THEOREM4",
    "THEOREM6",
    "on",
    "noise_variances",
    "pe_lower_bound_cached",
]


def _fr(x: Any) -> Fraction:
    return x if isinstance(x, Fraction) else Fraction(x)


def _key(phis: Any) -> tuple:
    return tuple(tuple(tuple(_fr(v) for v in row) for row in ph) for ph in phis)


@lru_cache(maxsize=4096)
def _pe(phis: tuple, N: int, alpha: Fraction) -> bool:
    from theorems.maths.sequences import pe_lower_bound_holds

    return pe_lower_bound_holds([[list(r) for r in ph] for ph in phis], N, alpha)


@lru_cache(maxsize=4096)
def _upper(phis: tuple, N: int, beta: Fraction) -> bool:
    from theorems.maths.sequences import pe_upper_bound_holds

    return pe_upper_bound_holds([[list(r) for r in ph] for ph in phis], N, beta)


def pe_lower_bound_cached(phis: Any, N: int, alpha: Fraction) -> bool:
    """:func:`theorems.maths.sequences.pe_lower_bound_holds`, cached on the exact data (the hypothesis and the
    relation's own guard decide the same persistency)."""
    return _pe(_key(phis), int(N), _fr(alpha))


def _is_int(x: Any) -> bool:
    f = _fr(x)
    return f.denominator == 1


# ---- P_0, lambda -------------------------------------------------------------------------------------------
@hypothesis("P_0 in P^n", "P_0 symmetric positive definite ((2.12); Theorem 3: P_0 in P^n)")
def P0_PD(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_psd, qmat

    P = qmat(inputs["P0"])
    return P == P.transpose() and is_psd(P) and P.det() != 0


@hypothesis("lambda in (0, 1]", "section 4.3: lambda in (0, 1]")
def LAMBDA(b: Any, inputs: Mapping[str, Any]) -> bool:
    return 0 < _fr(inputs["lam"]) <= 1


# ---- persistency ---------------------------------------------------------------------------------------------
def _window(inputs: Mapping[str, Any]) -> bool:
    return _is_int(inputs["N"]) and int(_fr(inputs["N"])) >= 1


def _persistent(inputs: Mapping[str, Any]) -> bool:
    N, alpha = int(_fr(inputs["N"])), _fr(inputs["alpha"])
    phis = inputs["phis"]
    return alpha > 0 and len(phis) >= N + 1 and _pe(_key(phis), N, alpha)


@hypothesis("(1.3): N > 0", "(1.3): a persistency window N > 0 (any N + 1 consecutive regressors)")
def WINDOW_13(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _window(inputs)


@hypothesis(
    "(1.3) persistent",
    "(1.3): a lower bound alpha > 0 with sum_{i=0}^N phi_{i+j}^T phi_{i+j} >= alpha I_n for every window j of the "
    "data (decided exactly; the data continue periodically as a persistent sequence with the same N and alpha)",
)
def PERSISTENT_13(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _persistent(inputs)


@hypothesis("Definition 3: N >= 1", "Definition 3: a persistency window N >= 1")
def WINDOW_DEF3(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _window(inputs)


@hypothesis(
    "(4.16) persistent",
    "Definition 3 (4.16): a lower bound alpha > 0 with alpha I_n <= sum_{i=0}^N phi_{i+j}^T phi_{i+j} for every "
    "window j of the data (decided exactly; the data continue periodically as a persistent sequence with the same N "
    "and alpha)",
)
def PERSISTENT_DEF3(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _persistent(inputs)


@hypothesis(
    "Definition 4: beta < oo",
    "Definition 4 (4.17): the upper bound beta < oo bounds lambda_max of every window sum (decided exactly)",
)
def UPPER_BOUND(b: Any, inputs: Mapping[str, Any]) -> bool:
    N, beta = int(_fr(inputs["N"])), _fr(inputs["beta_up"])
    return beta > 0 and _upper(_key(inputs["phis"]), N, beta)


# ---- forgetting rates ----------------------------------------------------------------------------------------------
@hypothesis("beta_k > 0", "Theorem 3 and Lemma 1: beta_k in (0, oo)")
def BETA_POSITIVE(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(_fr(x) > 0 for x in inputs["betas"])


@hypothesis("beta_k >= 1", "Theorems 4-6: beta_k >= 1 for all k")
def BETA_GE_1(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(_fr(x) >= 1 for x in inputs["betas"])


# ---- the noise -----------------------------------------------------------------------------------------------------
def _V(inputs: Mapping[str, Any]) -> Any:
    from oracles.numerics.exact import qmat

    return qmat(inputs["V"])


def _p_matches(inputs: Mapping[str, Any], V: Any) -> bool:
    phis = inputs.get("phis")
    return not phis or len(phis[0]) == V.nrows()


@hypothesis(
    "V in N^p, V != 0",
    "Theorem 6 (and Theorem 2): (nu_k) an R^p-valued stationary Gaussian white noise with variance V in N^p; V = 0 "
    "(no noise) is excluded so that no refutation rests on a degenerate 'noise'; singular V != 0 is allowed",
)
def NOISE_V(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_psd

    V = _V(inputs)
    nonzero = any(V[i, j] != 0 for i in range(V.nrows()) for j in range(V.ncols()))
    return V == V.transpose() and is_psd(V) and nonzero and _p_matches(inputs, V)


@hypothesis("V in P^p", "the corrected forms: the noise variance V positive definite (lambda_min(V) > 0)")
def NOISE_V_PD(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_psd

    V = _V(inputs)
    return V == V.transpose() and is_psd(V) and V.det() != 0 and _p_matches(inputs, V)


# ---- the printed shape of Theorem 4 -------------------------------------------------------------------------------------
@hypothesis(
    "phi_k in R^{n x n}",
    "Theorem 4 as printed: (phi_k) in R^{n x m} with theta in R^n and y_k = phi_k theta typechecks only for m = n "
    "(square regressors, p = n); ch4.convergence.regressor-shape",
)
def SQUARE_REGRESSOR(b: Any, inputs: Mapping[str, Any]) -> bool:
    phis = inputs["phis"]
    return bool(phis) and len(phis[0]) == len(phis[0][0])


@hypothesis(
    "p = n",
    "(2.15)/(2.18) as printed: I_n + phi_k P_k phi_k^T (n x n plus p x p) typechecks only for p = n; ch2.rls.2-15",
)
def P_EQUALS_N(b: Any, inputs: Mapping[str, Any]) -> bool:
    phis = inputs["phis"]
    return bool(phis) and len(phis[0]) == len(phis[0][0])


# ---- the hypothesis sets of the results ---------------------------------------------------------------------------------
#: Theorem 1 (section 2.2.1): persistent as in (1.3), nu_k = 0 (the relations compute y_k), P_0 in P^n
THEOREM1 = (P0_PD, WINDOW_13, PERSISTENT_13)
#: Theorem 3 and Lemma 1: P_0 in P^n, beta_k > 0
THEOREM3 = (P0_PD, BETA_POSITIVE)
#: Theorem 4 (and Theorem 5, Corollary 4.1 "under the assumptions of Theorem 4"): persistent (Definition 3),
#: y_k = phi_k theta (the relations compute y_k), beta_k >= 1, P_0 in P^n
THEOREM4 = (P0_PD, WINDOW_DEF3, PERSISTENT_DEF3, BETA_GE_1)
#: Theorem 6: Theorem 4's and a finite upper bound beta (Definition 4), the noise variance V; theta_0 ~ N(theta, P_0)
#: is built into the relations (covariance propagation from P_0)
THEOREM6 = (*THEOREM4, UPPER_BOUND, NOISE_V)


def on(hyps: Iterable[Hypothesis], *relations: Relation | str) -> list[Hypothesis]:
    """Copies of ``hyps`` that apply only to ``relations`` (relations or their names)."""
    names = tuple(r if isinstance(r, str) else r.name for r in relations)
    return [replace(h, relations=names) for h in hyps]


# ---- noise variances ------------------------------------------------------------------------------------------------
@st.composite
def noise_variances(draw: Any, p: int, *, decades: int = 6, definite: bool = False) -> list[list[Fraction]]:
    """Exact noise variances ``V in N^p``, ``V != 0``: positive definite with eigenvalues over
    ``10^-decades .. 10^decades`` (ill-conditioned), tiny and huge multiples of I, and -- unless
    ``definite`` -- singular but nonzero ones (``p >= 2``): rank-one ``v v^T`` and diagonal with zeros."""
    from theorems.maths import sequences as SQ

    kinds = ["spd", "scaled-identity"] + ([] if definite or p < 2 else ["rank-one", "diagonal-singular"])
    kind = draw(st.sampled_from(kinds))
    if kind == "spd":
        return draw(SQ.spd_matrices(p, decades=decades))
    if kind == "scaled-identity":
        e = draw(st.integers(-decades, decades))
        return [[Fraction(10) ** e if i == j else Fraction(0) for j in range(p)] for i in range(p)]
    if kind == "rank-one":
        v = draw(SQ.vectors(p, scale_exp=2).filter(lambda u: any(x != 0 for x in u)))
        return [[v[i] * v[j] for j in range(p)] for i in range(p)]
    d = [Fraction(10) ** draw(st.integers(-decades, decades)) for _ in range(p)]
    zero = draw(st.lists(st.booleans(), min_size=p, max_size=p).filter(lambda z: any(z) and not all(z)))
    return [[(Fraction(0) if zero[i] else d[i]) if i == j else Fraction(0) for j in range(p)] for i in range(p)]
