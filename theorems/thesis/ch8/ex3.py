"""Chapter 8, section 8.6: Example 3 (8.15) -- unbounded steps mu_k = k^2.

(8.15) prints ``phi_k = diag(0, 1/k)`` for even ``k`` (from ``k = 0``) and ``diag(1/sqrt(k), 0)`` for odd
``k``.  With ``mu_k = k^2`` the error maps are ``diag(1, 1 - k^2/k^2) = diag(1, 0)`` at even ``k >= 2`` and
``diag(1 - k^2/k, 1) = diag(1 - k, 1)`` at odd ``k``: the first coordinate of the error vanishes at
``k = 1``, the second at ``k = 2``, so ``x_3 = theta`` for every ``x_0`` (``mu_0 = 0`` makes the step
``k = 0`` the identity, whatever ``phi_0`` is).  GAS holds -- but not by Theorem 14: (8.14) fails at
every odd ``k >= 3`` (``mu_k lambda_max(phi_k^T phi_k) = k``) and ``(phi_k)`` is not weakly ultimately
positive (the block sums tend to 0).  Decided exactly, the limits by sympy.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch8 import _sgd as G

SEC = {"chapter": 8, "section": "8.6", "label": "Example 3"}
kk = sp.Symbol("k", positive=True, integer=True)


def _gram(k: int) -> flint.fmpq_mat:
    """phi_k^T phi_k of (8.15) for k >= 1 (diag(0, 1/k^2) even, diag(1/k, 0) odd); phi_0 is read as 0."""
    if k == 0:
        return flint.fmpq_mat(2, 2)
    if k % 2 == 0:
        return flint.fmpq_mat([[0, 0], [0, flint.fmpq(1, k * k)]])
    return flint.fmpq_mat([[flint.fmpq(1, k), 0], [0, 0]])


def _defined(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(Fraction(inputs["k"]))
    bad = 1 if (k % 2 == 0 and k == 0) else 0  # the entry 1/k of the even branch at k = 0
    return Measure(margin=flint.fmpq(bad), test="==0", quantities={"k": k, "undefined entries": bad})


R_DEF = Relation(
    "8.15-defined", "every entry of phi_k in (8.15) is defined (1/k, 1/sqrt(k))", _defined, trust="arithmetic"
)


claim(
    "ch8.ex3.regressor", **SEC, equations=("(8.15)",), kind="example", form="well-formed",
    statement="For all k in N_0, define phi_k = [[0, 0], [0, 1/k]] for k = 0, 2, 4, ..., and phi_k = [[1/sqrt(k), 0], "
    "[0, 0]] for k = 1, 3, 5, ... (8.15).",
    checks=[Fuzzed(R_DEF, st.fixed_dictionaries({"k": st.integers(0, 40)}), try_exact=True)],
    title="(8.15) for every k in N_0.",
    notes="phi_0 has the entry 1/0.  With mu_0 = 0^2 = 0 the step k = 0 does nothing whatever phi_0 is, so the example's conclusion does not depend on it; the claims below read phi_0 = 0.",
)


def _maps(K: int) -> list[flint.fmpq_mat]:
    return [G.eye(2) - _gram(k) * (k * k) for k in range(K)]  # I - mu_k phi_k^T phi_k, mu_k = k^2


def _gas(b: Any, inputs: Mapping[str, Any]) -> Measure:
    K = int(Fraction(inputs["K"]))
    Ms = _maps(K)
    P = G.eye(2)
    worst_growth = flint.fmpq(0)
    for k in range(K):
        P = Ms[k] * P
        worst_growth = max(worst_growth, G.norm_sq(P))  # ||x_{k+1} - theta|| <= sqrt(this) ||x_0 - theta||
    P3 = G.product(Ms[:3], 2)
    dead = G.norm_sq(P3)  # 0: x_3 = theta for every x_0, and theta is fixed by every later map
    later = all(Mk * flint.fmpq_mat(2, 1) == flint.fmpq_mat(2, 1) for Mk in Ms)
    mu_lim = sp.limit(kk**2, kk, sp.oo)
    ok = dead == 0 and worst_growth <= 1 and later and mu_lim == sp.oo
    return Measure(
        margin=flint.fmpq(0 if ok else 1),
        test="==0",
        quantities={
            "||prod_{k<3} (I - mu_k phi_k^T phi_k)||^2": dead,
            "max_k ||prod_{j<k}||^2 (stability)": worst_growth,
            "lim mu_k": sp.sstr(mu_lim),
        },
    )


R_GAS = Relation(
    "ex3-gas",
    "theta is GAS although mu_k = k^2 is unbounded: the error maps of (8.5) multiply to 0 after k = 2 (x_3 = theta for "
    "every x_0) and no partial product has norm above 1",
    _gas,
    trust="exact rational arithmetic; sympy limit",
)


def _h814(b: Any, inputs: Mapping[str, Any]) -> Measure:
    K = int(Fraction(inputs["K"]))
    # mu_k <= 1/lambda_max(phi_k^T phi_k), i.e. k^2 lambda_max(phi_k^T phi_k) <= 1 (k >= 1)
    return Measure(margin=min(1 - (k * k) * G.lmax(_gram(k)) for k in range(1, K)), test=">=0")


def _hwup(b: Any, inputs: Mapping[str, Any]) -> Measure:
    # blocks U_j = {2j, 2j+1}: lambda_min(diag(1/(2j+1), 1/(2j)^2)) = 1/(2j)^2 for j >= 1 -> 0; with any uniformly
    # bounded partition (blocks of at most M steps from k onwards) the entries are at most M/k -> 0
    lim = sp.limit(sp.Min(1 / (2 * kk + 1), 1 / (2 * kk) ** 2), kk, sp.oo)
    bound = sp.limit(sp.Symbol("M", positive=True) / kk, kk, sp.oo)
    return Measure(margin=flint.fmpq(0) if (lim == 0 and bound == 0) else flint.fmpq(1), test=">0")


H_814 = Hypothesis("(8.14): mu_k <= 1/lambda_max(phi_k^T phi_k)", "k = 1..K-1, exact", _h814, ("ex3-gas",))
H_WUP = Hypothesis(
    "Theorem 14: (phi_k) weakly ultimately positive",
    "liminf lambda_min of the block sums > 0 (sympy limit; any uniformly bounded partition)",
    _hwup,
    ("ex3-gas",),
)
PRINTED = {"K": 12}


claim(
    "ch8.ex3.hypotheses", **SEC, equations=("(8.15)", "(8.14)"), kind="example", form="parameters",
    statement="Let theta = [1 2]^T, phi_k by (8.15), y_k = phi_k theta, J_k(x) = 1/2 ||y_k - phi_k x||^2. Let mu_k = k^2 "
    "and consider the uniformly bounded interval partition given in Example 2. Then Theorem 14 [applies].",
    reading="phi_0 read as 0 (ch8.ex3.regressor).  The printed numbers are checked against Theorem 14's hypotheses.",
    about=("ch8.gas.theorem14",), hypotheses=[H_814, H_WUP],
    checks=[Given(R_GAS, PRINTED, "(8.15), mu_k = k^2, k < 12")], title="Example 3's numbers against Theorem 14.",
    notes="""As stated.

    (8.14) on k = 1..11 exactly; weak ultimate positivity by sympy limits of the block sums' lambda_min.

    mu_k lambda_max(phi_k^T phi_k) = 1 at even k (the (8.14) boundary) and k at odd k: (8.14) fails from k = 3 on (9 > 3).  The block sums diag(1/(2j+1), 1/(4j^2)) tend to 0, so (phi_k) is not weakly ultimately positive either; (mu_k) is ultimately positive.""",
)


claim(
    "ch8.ex3.gas", **SEC, equations=("(8.15)",), kind="example", form="behaviour",
    statement="Then Theorem 14 implies that theta is the GAS equilibrium of (8.5)-(8.6). Note that theta is GAS even "
    "though mu_k is unbounded.",
    reading="phi_0 read as 0 (any value: mu_0 = 0).  The statement: theta is GAS with mu_k -> oo; the justification: "
    "Theorem 14's hypothesis (8.14).",
    about=("ch8.gas.theorem14",),
    checks=[
        Given(R_GAS, PRINTED, "(8.15), mu_k = k^2, k < 12", instance=False),
        Given(
            Relation(
                "ex3-8.14", "Theorem 14 applies: (8.14) mu_k <= 1/lambda_max(phi_k^T phi_k)", _h814, trust="exact"
            ),
            PRINTED,
            "(8.15), mu_k = k^2, k = 1..11",
            instance=False,
            role="justification",
        ),
    ],
    title="Example 3: GAS with unbounded steps, but not by Theorem 14.",
    notes="""As stated.

    The products of the error maps I - k^2 phi_k^T phi_k: zero from k = 3 on, every partial product of norm <= 1, theta fixed by every map (exact); lim k^2 = oo (sympy).  Justification: (8.14) at k = 3.

    The convergence is exact in three steps: the odd steps overshoot (factor 1 - k) only in the coordinate the first step has already zeroed.""",
)
