"""Chapter 8, section 8.2.5: Example 1 (8.8) -- zero regret without attractivity.

Example 1 takes ``A in N^n \\ {0}`` with ``||A|| <= 1`` and ``rank(A) < n``, the costs ``J_1(x) =
x^T A x`` and ``J_2(x) = x^T (I_n - A) x`` and the sequence ``(J_1, J_2, J_1, ...)`` (``J_k`` is
``J_1`` for even ``k``).  ``M_{J_1} = N(A)``, ``M_{J_2} = N(I - A)``, whose intersection is ``{0}``.
The example needs nonzero ``y_2 in N(I_n - A)``, which exists only when ``lambda_max(A) = 1``
(``||A|| = 1``): for ``||A|| < 1``, ``I_n - A`` is nonsingular.  Everything is decided exactly
(rational ``A`` with rational eigenvectors); the divergence is a sympy limit.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import is_psd, parse_exact, qmat
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given, reduction
from theorems.maths.limits import prove_limit
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.common.problems import guarded

SEC = {"chapter": 8, "section": "8.2.5", "label": "Example 1"}
TRUST = "exact rational arithmetic (flint fmpq_mat)"


def _A(n: int, d: list[Fraction], Qr: list[list[Fraction]]) -> list[list[Fraction]]:
    return [[sum((d[i] * Qr[i][a] * Qr[i][c] for i in range(n)), Fraction(0)) for c in range(n)] for a in range(n)]


def _examples(*, top: str, alpha_gt_1: bool = False) -> Any:
    """``A = Q diag(d) Q^T`` with ``d`` in ``[0, 1]``, one ``d_i = 0`` at least (rank < n); ``top``:
    ``"any"`` (lambda_max in (0, 1]), ``"one"`` (lambda_max = 1, ||A|| = 1)."""

    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        n = draw(st.integers(2, 3))
        _, d, Qr = draw(S.eigen_spd(n, Fraction(0), Fraction(1)))
        d = list(d)
        d[0] = Fraction(0)
        if top == "one" or (top == "any" and draw(st.booleans())):
            d[-1] = Fraction(1)
        elif d[-1] == 0:
            d[-1] = Fraction(1, 2)
        return {
            "A": _A(n, d, Qr),
            "alpha": draw(
                st.one_of(S.interval(1, 4), st.just(Fraction(2)))
                if alpha_gt_1
                else st.one_of(S.interval(1, 4), st.just(Fraction(2)), S.interval(-2, 1, lo_closed=True))
            ),
            "s1": draw(S.positive(-3, 3)),
            "s2": draw(S.positive(-3, 3)),
            "T": draw(st.integers(1, 10)),
        }

    return build()


def _norm_le_1(A: flint.fmpq_mat) -> bool:
    n = A.nrows()
    return is_psd(G.eye(n) - A)


@hypothesis(
    "Example 1: A in N^n \\ {0}, ||A|| <= 1, rank(A) < n",
    "A symmetric positive semidefinite, nonzero, I - A positive semidefinite, det(A) = 0 (exact)",
)
def H_EX1(b: Any, inputs: Mapping[str, Any]) -> bool:
    A = qmat(inputs["A"])
    return A == A.transpose() and is_psd(A) and A.rank() > 0 and _norm_le_1(A) and A.rank() < A.nrows()


@hypothesis("||A|| = 1 (lambda_max(A) = 1)", "I - A singular (exact)")
def H_NORM1(b: Any, inputs: Mapping[str, Any]) -> bool:
    A = qmat(inputs["A"])
    return (G.eye(A.nrows()) - A).det() == 0


# ---- A1, A2 --------------------------------------------------------------------------------------------------------
@guarded
def _a1(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A = qmat(inputs["A"])
    n = A.nrows()
    I = G.eye(n)
    common = G.nullity(G.stack([A, I - A]))  # M_{J_1} cap M_{J_2} = N(A) cap N(I - A)
    psd2 = is_psd(I - A) and (I - A).rank() > 0  # J_2 is an A4 quadratic too
    return Measure(
        margin=flint.fmpq(-common if psd2 else -1),
        test="==0",
        quantities={"dim(N(A) cap N(I - A))": common, "I - A in N^n \\ {0}": psd2},
    )


R_A1 = Relation(
    "ex1-A1-A2",
    "M_{J_1} cap M_{J_2} = N(A) cap N(I_n - A) = {0}: calJ = {J_1, J_2} satisfies A1 (one common minimiser) and "
    "the alternating sequence is exhaustive (A2)",
    _a1,
    trust=TRUST,
)


claim(
    "ch8.ex1.assumptions", **SEC, kind="example", form="statement",
    statement="Let A in N^n \\ {0}, ||A|| <= 1, and rank(A) < n, define J_1(x) = x^T A x and J_2 = x^T (I_n - A) x, and "
    "let calJ = {J_1, J_2} and (J_k) = (J_1, J_2, J_1, J_2, ...). Then calJ satisfies A1 and (J_k) satisfies A2.",
    hypotheses=[H_EX1], checks=[Fuzzed(R_A1, _examples(top="any"))], title="Example 1: A1 and A2 hold.",
    notes='Fuzzed A (n = 2, 3; eigenvalues in [0, 1] with a zero one, lambda_max = 1 or below): N(A) cap N(I - A) = {0} (exact rank), I - A in N^n \\ {0}.',
)


# ---- N(I - A) != {0} -----------------------------------------------------------------------------------------------
@guarded
def _nulls(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A = qmat(inputs["A"])
    I = G.eye(A.nrows())
    n1, n2 = G.nullity(A), G.nullity(I - A)
    return Measure(
        margin=flint.fmpq(min(n1, n2)),
        test=">0",
        quantities={"dim N(A)": n1, "dim N(I_n - A)": n2, "lambda_max(A)": G.lmax(A)},
    )


R_NULLS = Relation(
    "ex1-null-spaces",
    "N(A) != {0} and N(I_n - A) != {0}, so that y_1 in N(A) \\ {0} and y_2 in N(I_n - A) \\ {0} exist",
    _nulls,
    trust=TRUST,
)
A_HALF = {"A": [[Fraction(1, 2), Fraction(0)], [Fraction(0), Fraction(0)]]}


claim(
    "ch8.ex1.null-spaces", **SEC, kind="example", form="statement",
    statement="Since N(A), N(I_n - A) != {0}, there exist y_1 in N(A) \\ {0} and y_2 in N(I_n - A) \\ {0}.",
    hypotheses=[H_EX1], checks=[Given(R_NULLS, A_HALF, "A = diag(1/2, 0)"), Fuzzed(R_NULLS, _examples(top="any"))],
    title="Example 1: both null spaces are nontrivial.",
    notes="""A = diag(1/2, 0) (inside the hypotheses: PSD, nonzero, ||A|| = 1/2 <= 1, rank 1 < 2), and fuzzed A with lambda_max(A) in (0, 1]: the dimensions of N(A) and N(I - A), exactly.

    N(A) != {0} follows from rank(A) < n, but N(I_n - A) != {0} needs the eigenvalue 1: for ||A|| < 1, I_n - A is positive definite and y_2 does not exist (A = diag(1/2, 0): I - A = diag(1/2, 1)).  The example needs ||A|| = 1, e.g. an orthogonal projection.""",
)


@guarded
def _nulls_iff(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A = qmat(inputs["A"])
    I = G.eye(A.nrows())
    top = G.lmax(A)
    agree = (G.nullity(I - A) > 0) == (top == 1)
    m = _nulls(b, inputs)
    return Measure(
        margin=m.margin if agree else flint.fmpq(-1),
        test=">0",
        quantities={**m.quantities, "N(I - A) != {0} iff ||A|| = 1": agree},
    )


R_NULLS_C = Relation(
    "ex1-null-spaces-corrected",
    "with ||A|| = 1: N(A) != {0} and N(I_n - A) != {0}; and N(I_n - A) != {0} iff lambda_max(A) = 1",
    _nulls_iff,
    trust=TRUST,
)


claim(
    "ch8.ex1.null-spaces.corrected", **SEC, kind="example", form="statement",
    statement="Corrected: with ||A|| = 1 (lambda_max(A) = 1, e.g. an orthogonal projection of rank < n), N(A) and "
    "N(I_n - A) are both nontrivial; N(I_n - A) != {0} if and only if ||A|| = 1.",
    corrects="ch8.ex1.null-spaces", hypotheses=[H_EX1, H_NORM1], checks=[Fuzzed(R_NULLS_C, _examples(top="one"))],
    title="Example 1 with ||A|| = 1.",
    notes="Fuzzed A with lambda_max(A) = 1 and a zero eigenvalue (n = 2, 3): both null spaces nontrivial, and the equivalence (exact eigenvalues).",
)


# ---- (8.8): zero regret --------------------------------------------------------------------------------------------
def _sequence(inputs: Mapping[str, Any]) -> tuple[flint.fmpq_mat, list[flint.fmpq_mat], flint.fmpq_mat, flint.fmpq_mat]:
    A = qmat(inputs["A"])
    I = G.eye(A.nrows())
    y1 = G.nullspace(A)[0] * G.fq(inputs["s1"])
    y2 = G.nullspace(I - A)[0] * G.fq(inputs["s2"])
    al = G.fq(inputs["alpha"])
    T = int(Fraction(inputs["T"]))
    xs = [(y1 if k % 2 == 0 else y2) * (al**k) for k in range(T + 1)]  # (8.8)
    return A, xs, y1, y2


def _J(A: flint.fmpq_mat, k: int, x: flint.fmpq_mat) -> flint.fmpq:
    """J_k of Example 1: x^T A x for even k (J_1), x^T (I - A) x for odd k (J_2)."""
    H = A if k % 2 == 0 else G.eye(A.nrows()) - A
    return (x.transpose() * H * x)[0, 0]


@guarded
def _regret(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, xs, _, _ = _sequence(inputs)
    T = len(xs) - 1
    worst = flint.fmpq(0)
    for t in range(1, T + 1):
        total = sum((_J(A, k, xs[k]) for k in range(t + 1)), flint.fmpq(0))
        n = A.nrows()
        H = sum((A if k % 2 == 0 else G.eye(n) - A for k in range(t + 1)), flint.fmpq_mat(n, n))
        x, _ = G.solution_set(H, flint.fmpq_mat(n, 1))  # the sum has no linear term: stationary at H x = 0
        assert x is not None
        minimum = (x.transpose() * H * x)[0, 0]  # a stationary point of the PSD quadratic: its minimum (0)
        worst = max(worst, abs(total - minimum))
    return Measure(margin=worst, test="==0", quantities={"max_T |R_T|": worst, "T": T})


R_REGRET = Relation(
    "8.8-zero-regret",
    "the sequence (8.8) x_k = alpha^k y_1 (k even), alpha^k y_2 (k odd) has R_T = 0 (8.7) for T = 1..T_max",
    _regret,
    trust=TRUST,
)


claim(
    "ch8.ex1.zero-regret", **SEC, equations=("(8.7)", "(8.8)"), kind="example", form="equality",
    statement="For all alpha in R, the sequence x_k = alpha^k y_1 (k even), alpha^k y_2 (k odd) (8.8) is well-defined "
    "and has R_T = 0 for all T > 0.",
    reading="y_2 exists only when ||A|| = 1 (ch8.ex1.null-spaces): decided there, for T up to 10.  J_k is J_1 for even "
    "k (the sequence (J_1, J_2, ...) starts at k = 0).",
    uses=("ch8.ex1.null-spaces",), hypotheses=[H_EX1, H_NORM1], checks=[Fuzzed(R_REGRET, _examples(top="one"))],
    title="Example 1 (8.8): identically zero regret.",
    notes="""As stated.

    Fuzzed A (||A|| = 1, rank < n), y_1, y_2 scaled from 1e-3 to 1e3, alpha in [-2, 4]: R_T of (8.7) for T = 1..10, exactly (the minimum of the sum from its stationarity equation).""",
)


# ---- divergence -----------------------------------------------------------------------------------------------------
kk = sp.Symbol("k", positive=True, integer=True)
aa, cc = sp.symbols("a c", positive=True)
GROWTH = (1 + aa) ** (2 * kk) * cc  # ||x_k - x*||^2 >= alpha^(2k) min(||y_1||^2, ||y_2||^2), alpha = 1 + a


@guarded
def _diverge(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, xs, y1, y2 = _sequence(inputs)
    al = G.fq(inputs["alpha"])
    c = min(G.sq(y1), G.sq(y2))
    ok = all(G.sq(x) >= al ** (2 * k) * c for k, x in enumerate(xs))  # x* = 0: ||x_k - x*||^2 = alpha^(2k) ||y||^2
    L = sp.limit(
        GROWTH.subs({aa: sp.Rational(parse_exact(al - 1)), cc: sp.Rational(parse_exact(c))}), kk, sp.oo
    )
    return Measure(
        margin=flint.fmpq(1 if (ok and L == sp.oo) else -1),
        test=">0",
        quantities={"lim alpha^(2k) min ||y_i||^2": sp.sstr(L), "bound holds on the prefix": ok},
    )


R_DIV = Relation(
    "8.8-divergence",
    "alpha > 1: ||x_k - x*||^2 >= alpha^(2k) min(||y_1||^2, ||y_2||^2) -> oo (x* = 0)",
    _diverge,
    trust="exact rational arithmetic; sympy exact limit",
)


def _div_sym(b: Any, inputs: Mapping[str, Any]) -> Measure:
    a, c = (sp.Rational(Fraction(inputs[k]).numerator, Fraction(inputs[k]).denominator) for k in ("a", "c"))
    L = sp.limit(GROWTH.subs({aa: a, cc: c}), kk, sp.oo)
    return Measure(margin=flint.fmpq(0 if L == sp.oo else 1), test="==0", quantities={"limit": sp.sstr(L)})


R_DIV_SYM = Relation(
    "8.8-growth-limit",
    "lim_{k -> oo} (1 + a)^(2k) c = oo for a, c > 0",
    _div_sym,
    trust="sympy exact limit",
)


@hypothesis("alpha > 1", "exact")
def H_ALPHA(b: Any, inputs: Mapping[str, Any]) -> bool:
    return G.fq(inputs["alpha"]) > 1


def check_divergence(ctx: Any) -> Any:
    """Fuzzed A, y_i, alpha in (1, 4]: the lower bound alpha^(2k) min ||y_i||^2 on the prefix (exact) and its limit (sympy); sympy proves lim (1 + a)^(2k) c = oo for symbolic a, c > 0."""
    yield fuzz(
        ctx,
        R_DIV_SYM,
        st.fixed_dictionaries({"a": S.positive(-3, 1), "c": S.positive(-3, 3)}),
        statement=R_DIV_SYM.name,
        examples=6,
    )
    yield reduction(
        prove_limit(R_DIV_SYM.name, R_DIV_SYM.text, GROWTH, kk, sp.oo, assumptions="a > 0, c > 0"),
        "the growth of the lower bound",
    )


claim(
    "ch8.ex1.divergence", **SEC, equations=("(8.8)",), kind="example", form="limit",
    statement="For all alpha > 1, however, it follows that lim_{k -> oo} ||x_k - x*|| = oo.",
    reading="x* = 0, the common minimiser; y_2 exists for ||A|| = 1 (ch8.ex1.null-spaces).",
    uses=("ch8.ex1.null-spaces",), hypotheses=[G.only(h, R_DIV) for h in (H_EX1, H_NORM1, H_ALPHA)],
    relations=[R_DIV_SYM],
    checks=[Fuzzed(R_DIV, _examples(top="one", alpha_gt_1=True), examples=lambda ctx: ctx.budget.scaled(12, 60, 300)), Computed(check_divergence, trust="exact rational arithmetic; sympy limit")],
    title="Example 1: the zero-regret sequence diverges for alpha > 1.", notes="As stated.",
)


# ---- the conclusion ---------------------------------------------------------------------------------------------
PROJ = {
    "A": [[Fraction(1), Fraction(0)], [Fraction(0), Fraction(0)]],
    "alpha": Fraction(2),
    "s1": Fraction(1),
    "s2": Fraction(1),
    "T": 10,
}


@guarded
def _conclusion(b: Any, inputs: Mapping[str, Any]) -> Measure:
    r = _regret(b, inputs)
    d = _diverge(b, inputs)
    ok = r.margin == 0 and d.margin > 0
    return Measure(
        margin=flint.fmpq(1 if ok else -1),
        test=">0",
        quantities={**r.quantities, **d.quantities},
    )


R_CONC = Relation(
    "ex1-zero-regret-not-attractive",
    "a sequence with R_T = 0 for every T whose distance to x* grows without bound",
    _conclusion,
    trust="exact rational arithmetic; sympy exact limit",
)


claim(
    "ch8.ex1.conclusion", **SEC, kind="remark", form="existence",
    statement="If calJ has costs with multiple global minimizers, then even achieving the ideal OCO performance of R_T = "
    "0 for all T > 0 is insufficient to guarantee GAS, or even attractivity of x*.",
    uses=("ch8.ex1.zero-regret", "ch8.ex1.divergence"), hypotheses=[H_EX1, H_NORM1, H_ALPHA],
    checks=[
        Given(
            R_CONC, PROJ, "A = diag(1, 0) (an orthogonal projection), y_1 = e_2, y_2 = e_1, alpha = 2", instance=False
        )
    ],
    title="Section 8.2.5: zero regret does not imply attractivity.",
    notes="One instance of Example 1 inside its hypotheses (A = diag(1, 0), alpha = 2): R_T = 0 for T = 1..10 and ||x_k - x*|| = 2^k.",
)
