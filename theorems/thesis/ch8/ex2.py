"""Chapter 8, section 8.6: Example 2 -- Example 1's costs with mu_k = min(1, 1/lambda_max(A)).

Example 1 prints ``J_1(x) = x^T A x`` and ``J_2(x) = x^T (I_n - A) x``, whose Hessians are ``2A`` and
``2(I_n - A)``; ``||A|| <= 1`` makes ``mu_k = min(1, 1/lambda_max(A)) = 1``.  Then (8.14) fails at the
``J_2`` steps (``1/lambda_max(2(I - A)) = 1/2``: ``rank(A) < n`` puts 0 in the spectrum of ``A``), and the
error maps ``I - 2A`` and ``2A - I`` multiply over a period to ``-(I - 2A)^2``, which has the eigenvalue
``-1`` on ``N(A)``: the error along a null vector of ``A`` flips sign forever.  With A4's normalisation
``J_1 = 1/2 x^T A x``, ``J_2 = 1/2 x^T (I - A) x`` the printed step satisfies (8.14) at its boundary and
the period product ``A (I - A)`` has spectral radius at most 1/4.  Everything is exact.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import is_psd, qmat
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Computed, Fuzzed, Given, prove_and_fuzz
from theorems.engine.symbolic import Statement
from theorems.thesis.ch8 import _sgd as G

SEC = {"chapter": 8, "section": "8.6", "label": "Example 2"}
TRUST = "exact rational arithmetic (spectra from the exact characteristic polynomial)"


def _A(n: int, d: list[Fraction], Qr: list[list[Fraction]]) -> list[list[Fraction]]:
    return [[sum((d[i] * Qr[i][a] * Qr[i][c] for i in range(n)), Fraction(0)) for c in range(n)] for a in range(n)]


@st.composite
def _admissible(draw: Any) -> dict[str, Any]:
    """Example 1's A: PSD, nonzero, ||A|| <= 1, rank < n (eigenvalues in [0, 1], one of them 0)."""
    n = draw(st.integers(2, 3))
    _, d, Qr = draw(S.eigen_spd(n, Fraction(0), Fraction(1)))
    d = list(d)
    d[0] = Fraction(0)
    if all(x == 0 for x in d):
        d[-1] = Fraction(1)
    return {"A": _A(n, d, Qr)}


def _hessians(A: flint.fmpq_mat, half: bool) -> list[flint.fmpq_mat]:
    """The Hessians of J_1, J_2: 2A, 2(I - A) as printed; A, I - A with A4's 1/2."""
    I = G.eye(A.nrows())
    f = flint.fmpq(1) if half else flint.fmpq(2)
    return [A * f, (I - A) * f]


def _mu(A: flint.fmpq_mat) -> flint.fmpq:
    """mu_k = min(1, 1/lambda_max(A)) (exact: the spectrum of A is rational here)."""
    top = G.lmax(A)
    return min(flint.fmpq(1), 1 / top)


def _gas(half: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        A = qmat(inputs["A"])
        mu = _mu(A)
        M = G.product([G.emap(H, mu) for H in _hessians(A, half)], A.nrows())  # one period {2k, 2k+1}
        margin, how = G.attractivity(M)
        return Measure(margin=margin, test=">0", quantities={"mu_k": mu, "decided by": how}, scale=1.0)

    return fn


R_GAS = Relation(
    "ex2-gas",
    "x* = 0 is GAS: the product (I - mu H_2)(I - mu H_1) of the error maps over a period, H_1 = 2A, H_2 = 2(I - A) "
    "(Example 1's J_1 = x^T A x, J_2 = x^T (I - A) x), mu = min(1, 1/lambda_max(A)), has spectral radius < 1",
    _gas(False),
    trust=TRUST,
)
R_GAS_HALF = Relation(
    "ex2-gas-half",
    "the same with A4's normalisation J_1 = 1/2 x^T A x, J_2 = 1/2 x^T (I - A) x (H_1 = A, H_2 = I - A)",
    _gas(True),
    trust=TRUST,
)


def _h_example(b: Any, inputs: Mapping[str, Any]) -> bool:
    A = qmat(inputs["A"])
    n = A.nrows()
    return A == A.transpose() and is_psd(A) and A.rank() > 0 and is_psd(G.eye(n) - A) and A.rank() < n


def _h_814(half: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        A = qmat(inputs["A"])
        mu = _mu(A)
        return Measure(margin=min(1 / G.lmax(H) - mu for H in _hessians(A, half)), test=">=0")

    return fn


def _h_wup(half: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        A = qmat(inputs["A"])
        H1, H2 = _hessians(A, half)  # phi^T phi of the two costs; U_k = {2k, 2k+1}
        return Measure(margin=G.lmin(H1 + H2), test=">0")

    return fn


def _hyps(half: bool, relation: str) -> list[Hypothesis]:
    h = "" if not half else " (Hessians A, I - A)"
    return [
        Hypothesis("Example 1: A in N^n \\ {0}, ||A|| <= 1, rank(A) < n", "exact", _h_example, (relation,)),
        Hypothesis(f"(8.14): mu_k <= 1/lambda_max(A_k){h}", "for both costs of the period", _h_814(half), (relation,)),
        Hypothesis(
            f"Theorem 14: (phi_k) weakly ultimately positive over U_k = {{2k, 2k+1}}{h}",
            "lambda_min of the block sum > 0",
            _h_wup(half),
            (relation,),
        ),
    ]


REPS = [
    ({"A": [[1, 0], [0, 0]]}, "A = diag(1, 0)"),
    (
        {"A": [[Fraction(1, 2), Fraction(1, 2)], [Fraction(1, 2), Fraction(1, 2)]]},
        "A = the projection onto [1 1]/sqrt(2)",
    ),
    ({"A": [[Fraction(1, 2), 0], [0, 0]]}, "A = diag(1/2, 0)"),
]


claim(
    "ch8.ex2.hypotheses", **SEC, kind="example", form="parameters",
    statement="Considering the cost set and sequence of Example 1, for all k in N_0, let mu_k = min(1, "
    "lambda_max^{-1}(A)), and let (U_k) = ({0, 1}, {2, 3}, {4, 5}, ...). Then Theorem 14 [applies].",
    reading="Example 1's costs are least-squares costs with y = 0 and phi^T phi their Hessians 2A and 2(I - A); the "
    "printed numbers are checked against Theorem 14's hypotheses.",
    about=("ch8.gas.theorem14",), hypotheses=_hyps(False, R_GAS.name),
    checks=[Given(R_GAS, inp, what) for inp, what in REPS], title="Example 2's numbers against Theorem 14.",
    notes="""As stated.

    Three admissible A (a coordinate and a rotated projection, and ||A|| = 1/2): (8.14) for both costs, weak ultimate positivity over the printed partition, exactly.

    mu_k = 1 while 1/lambda_max(2(I - A)) = 1/2 for every admissible A (lambda_min(A) = 0): (8.14) fails at every odd k, by a factor 2, and at the even k too when ||A|| > 1/2 (1/lambda_max(2A) = 1/(2 ||A||)).  The printed mu_k treats A as the Hessian, i.e. J_1 = 1/2 x^T A x.""",
)


claim(
    "ch8.ex2.gas", **SEC, kind="example", form="behaviour",
    statement="Then Theorem 14 implies that x* = 0 is the GAS equilibrium of (8.5)-(8.6).",
    reading="With the printed costs of Example 1 (J_1 = x^T A x, J_2 = x^T (I_n - A) x) and mu_k = min(1, 1/lambda_max(A)): "
    "on these period-2 data GAS holds iff the period product has spectral radius < 1.",
    about=("ch8.gas.theorem14",), hypotheses=_hyps(False, R_GAS.name)[:1],
    checks=[Given(R_GAS, REPS[0][0], REPS[0][1]), Fuzzed(R_GAS, _admissible(), try_exact=True)],
    title="Example 2 as printed: the error along N(A) never decays.",
    notes="""As stated.

    A = diag(1, 0) and fuzzed admissible A (n = 2, 3): the spectral radius of (2A - I)(I - 2A) = -(I - 2A)^2, exactly.

    For x_0 = v in N(A): x_1 = v (J_1's gradient 2 A v = 0), x_2 = v - 2 (I - A) v = -v, and so on: x_k = +-v for every k.""",
)


t = sp.Symbol("t", real=True)
PERIOD_EIG = Statement(
    "ex2-half-eigenvalue",
    "each eigenvalue t (1 - t) of A (I - A), t in [0, 1] an eigenvalue of A, is at most 1/4 < 1",
    (t,),
    (("0 <= t", t >= 0), ("t <= 1 (||A|| <= 1)", t <= 1)),
    t * (1 - t) <= sp.Rational(1, 4),
)


def check_gas_corrected(ctx: Any) -> Any:
    """The three representative A and fuzzed admissible A: Theorem 14's hypotheses (as this claim's, decided exactly) and the spectral radius of A (I - A); z3 proves t (1 - t) <= 1/4 on [0, 1] (the eigenvalues of the period product, a reduction)."""
    yield from prove_and_fuzz(
        ctx, PERIOD_EIG, st.fixed_dictionaries({"t": S.unit(closed=True)}), lemma=True, examples=10
    )


claim(
    "ch8.ex2.gas.corrected", **SEC, kind="example", form="behaviour",
    statement="Corrected: with A4's normalisation J_1(x) = 1/2 x^T A x, J_2(x) = 1/2 x^T (I_n - A) x, mu_k = min(1, "
    "lambda_max^{-1}(A)) = 1 satisfies (8.14) (with equality at the J_2 steps), (phi_k) is weakly ultimately positive "
    "over the printed partition, and x* = 0 is GAS: the period product A (I - A) has spectral radius <= 1/4.",
    corrects="ch8.ex2.gas", about=("ch8.gas.theorem14",), hypotheses=_hyps(True, R_GAS_HALF.name),
    relations=[PERIOD_EIG.relation()],
    checks=[*[*(Given(R_GAS_HALF, inp, what) for inp, what in REPS), Fuzzed(R_GAS_HALF, _admissible(), try_exact=True)], Computed(check_gas_corrected, trust="exact rational arithmetic; z3 (the scalar core)")],
    title="Example 2 with A4's normalisation: Theorem 14 applies and GAS holds.",
)
