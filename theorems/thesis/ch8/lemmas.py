"""Chapter 8, section 8.4: Lemmas 11-13 ((8.12)) and the remark on uniform boundedness.

Lemmas 11 and 13 are decided exactly on periodic data (limsup/liminf/lim of a periodic sequence
are its max/min/constant value over one period, the partition repeating with the data); Lemma 12 by
exact sympy limits of closed-form sequences summed over the blocks; the remark after Lemma 12 by
sympy (``H_{2k} - H_k -> log 2``) and exact partial sums.  The proof of Lemma 13 is checked step by
step: its eigenvector identity (refuted as printed: it holds for the eigenvector of
``lambda_min``) and its passage from ``limsup ||I - mu_k A_k|| = 1`` to ``limsup (1 - ||I - mu_k
A_k||) = 0`` (a limsup taken for a liminf: unjustified).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.backends import UndecidableError
from oracles.numerics.exact import is_psd, qmat, rmax, rmin
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import Outside, guarded

SEC = {"chapter": 8, "section": "8.4"}
TRUST = "exact rational arithmetic; norms from exact or Arb-enclosed eigenvalues"


# ---- Lemma 11 ------------------------------------------------------------------------------------------------------
@st.composite
def _l11(draw: Any, *, hold: bool) -> dict[str, Any]:
    """Periodic A_k in N^n with ||A_k|| <= 1; ``hold``: each block's matrices share a unit eigenvector with
    eigenvalue 1, so every block product has norm 1 (the lemma's hypothesis, periodic form)."""
    n, L = draw(st.integers(1, 3)), draw(st.integers(1, 3))
    m = draw(st.integers(1, 2))
    As = []
    for _ in range(m):
        _, _, Qr = draw(S.eigen_spd(n, Fraction(1), Fraction(2)))
        for _ in range(L):
            d = [draw(S.interval(0, 1, lo_closed=True, hi_closed=True)) for _ in range(n)]
            if hold:
                d[0] = Fraction(1)
            As.append(
                [[sum((d[i] * Qr[i][a] * Qr[i][c] for i in range(n)), Fraction(0)) for c in range(n)] for a in range(n)]
            )
    return {"As": As, "L": L}


def _psd_norm1(As: list[Any]) -> bool:
    for A in As:
        Am = qmat(A)
        if Am != Am.transpose() or not is_psd(Am) or not is_psd(G.eye(Am.nrows()) - Am):
            return False
    return True


@hypothesis("A_k in N^n, ||A_k|| <= 1", "exact: A_k and I - A_k positive semidefinite")
def H_L11(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _psd_norm1(inputs["As"])


def _blocks_of(inputs: Mapping[str, Any]) -> tuple[list[flint.fmpq_mat], list[range], int]:
    As = [qmat(A) for A in inputs["As"]]
    L = int(Fraction(inputs["L"]))
    if L < 1 or len(As) % L:
        raise Outside("the period is a multiple of the block length L")
    return As, G.blocks(len(As), L), As[0].nrows()


@hypothesis(
    "lim_k ||prod_{j in U_k} A_j|| = 1",
    "periodic data: every block product of one period has norm exactly 1 (I - P^T P singular and PSD)",
)
def H_L11_LIM(b: Any, inputs: Mapping[str, Any]) -> bool:
    try:
        As, Us, n = _blocks_of(inputs)
    except Outside:
        return False
    for U in Us:
        P = G.product([As[j] for j in U], n)
        D = G.eye(n) - P.transpose() * P
        if D.det() != 0 or not is_psd(D):
            return False
    return True


@guarded
def _l11_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    As, _, n = _blocks_of(inputs)
    off = sum(1 for A in As if (G.eye(n) - A).det() != 0)  # ||A_k|| = lambda_max(A_k) < 1
    return Measure(margin=flint.fmpq(off), test="==0", quantities={"steps with ||A_k|| < 1": off})


R_L11 = Relation(
    "lemma11-periodic",
    "periodic (A_k) with ||prod_{j in U_k} A_j|| = 1 for every block: ||A_k|| = 1 for every k (lim ||A_k|| = 1)",
    _l11_rel,
    trust="exact rational arithmetic",
)


@guarded
def _l11_chain(b: Any, inputs: Mapping[str, Any]) -> Measure:
    As, Us, n = _blocks_of(inputs)
    ex = G.exact_of(b)
    items = []
    for U in Us:
        P = G.product([As[j] for j in U], n)
        lhs = G.norm_sq(P, exact=ex)
        norms = [G.lmax(As[j]) ** 2 for j in U]  # ||A_j||^2 (A_j PSD)
        prod = flint.fmpq(1)
        for v in norms:
            prod = prod * v
        items.append(prod - lhs)  # ||prod A_j|| <= prod ||A_j||
        for v in norms:
            items.append(v - prod)  # prod ||A_j|| <= ||A_j||
            items.append(1 - v)  # ||A_j|| <= 1
    return Measure(margin=rmin(items), test=">=0", quantities={"blocks": len(Us)})


R_L11C = Relation(
    "lemma11-chain",
    "||prod_{j in U_k} A_j|| <= prod_{j in U_k} ||A_j|| <= ||A_j|| <= 1 for j in U_k (the proof's chain)",
    _l11_chain,
    trust=TRUST,
)


claim(
    "ch8.lemmas.lemma11", **SEC, label="Lemma 11", kind="lemma", form="limit",
    statement="Let (U_k) be a bounded interval partition of N_0 and, for all k >= 0, let A_k in N^n, with ||A_k|| <= 1 "
    "and lim_k ||prod_{j in U_k} A_j|| = 1. Then lim_k ||A_k|| = 1.",
    reading="Decided exactly on periodic data (the limit of a periodic sequence exists iff it is constant) and, for "
    "the proof, its termwise chain on any blocks.",
    hypotheses=[H_L11, G.only(H_L11_LIM, "lemma11-periodic")],
    checks=[Fuzzed(R_L11, _l11(hold=True)), Fuzzed(R_L11C, _l11(hold=False), try_exact=True)],
    title="Lemma 11: block products of norm 1 force factors of norm 1.",
    notes="""As stated.

    Periodic A_k in N^n (n <= 3, blocks of 1-3, eigenvalues in [0, 1] at both ends) whose block products have norm exactly 1: every ||A_k|| = 1 (exact); on any such A_k, the chain ||prod A_j|| <= prod ||A_j|| <= ||A_j|| <= 1 (Arb or exact eigenvalues).

    The proof uses j both as the product's index and as a fixed element of U_k.""",
)


# ---- Lemma 12 ------------------------------------------------------------------------------------------------------
kk, jj = sp.symbols("k j", positive=True, integer=True)


def _seq(kind: str, C: sp.Expr, s: sp.Expr) -> sp.Expr:
    """Closed forms a_j -> 0: C (j+1)^-s, C s^j (0 < s < 1), C (-1)^j/(j+1)."""
    if kind == "power":
        return C * (jj + 1) ** (-s)
    if kind == "geometric":
        return C * s**jj
    return C * (-1) ** jj / (jj + 1)


def _l12(b: Any, inputs: Mapping[str, Any]) -> Measure:
    kind = {0: "power", 1: "geometric", 2: "alternating"}[int(Fraction(inputs["kind"]))]
    L = int(Fraction(inputs["L"]))
    C = sp.Rational(Fraction(inputs["C"]).numerator, Fraction(inputs["C"]).denominator)
    s = sp.Rational(Fraction(inputs["s"]).numerator, Fraction(inputs["s"]).denominator)
    if L < 1 or s <= 0 or (kind == "geometric" and s >= 1):
        return Measure(outside="a_k -> 0 and a uniformly bounded partition (L >= 1)", test="==0")
    a = _seq(kind, C, s)
    if kind == "geometric":  # C s^(Lk + i) written as C s^i (s^L)^k, a form sympy's limit handles
        block = sum(C * s**i * (s**L) ** kk for i in range(L))
    elif kind == "alternating":  # (-1)^(Lk + i) = +-(-1)^i: |block sum| = |sum_i C (-1)^i / (Lk + i + 1)|
        block = sum(C * (-1) ** i / (L * kk + i + 1) for i in range(L))
    else:
        block = sum(a.subs(jj, L * kk + i) for i in range(L))  # sum over U_k = {Lk, ..., Lk + L - 1}
    try:
        lim = sp.limit(block, kk, sp.oo)
    except (NotImplementedError, ValueError, TypeError) as exc:
        raise UndecidableError(f"sympy: {exc}") from None
    if lim.free_symbols or not lim.is_number:  # sympy could not compute it: undecided, never a failure
        raise UndecidableError(f"sympy returned {lim}")
    return Measure(margin=flint.fmpq(0 if lim == 0 else 1), test="==0", quantities={"limit": sp.sstr(lim), "L": L})


R_L12 = Relation(
    "lemma12-closed-forms",
    "a_j -> 0 (C (j+1)^-s, C s^j, C (-1)^j/(j+1)) and U_k = {Lk, ..., Lk + L - 1}: lim_k sum_{j in U_k} a_j = 0",
    _l12,
    trust=f"sympy {sp.__version__} exact limits",
)


claim(
    "ch8.lemmas.lemma12", **SEC, label="Lemma 12", kind="lemma", form="limit",
    statement="Let (U_k) be a uniformly bounded interval partition of N_0 and let (a_k) in R be a sequence such that "
    "lim a_k = 0. Then lim_k sum_{j in U_k} a_j = 0.",
    reading="Decided by exact limits of closed-form sequences over uniform blocks.",
    checks=[
        Fuzzed(
            R_L12,
            st.fixed_dictionaries(
                {
                    "kind": st.integers(0, 2),
                    "L": st.integers(1, 5),
                    "C": st.one_of(st.just(Fraction(1)), S.positive(-3, 3)),
                    "s": st.one_of(S.interval(0, 1), st.sampled_from([Fraction(1), Fraction(2), Fraction(1, 2)])),
                }
            ),
            examples=lambda ctx: ctx.budget.scaled(10, 40, 200),
        )
    ],
    title="Lemma 12: block sums of a null sequence over a uniformly bounded partition vanish.",
    notes="""As stated.

    sympy exact limits of the block sums of C (j+1)^-s (s down to 0+, the slowest decay), C s^j and C (-1)^j/(j+1), blocks of 1-5.""",
)


# ---- the remark after Lemma 12 -------------------------------------------------------------------------------------
PRINTED_BLOCKS = {0: [0], 1: [1], 3: [2, 3], 4: [4, 5, 6], 5: [7, 8, 9, 10]}


def _labels(b: Any, inputs: Mapping[str, Any]) -> Measure:
    bad = [k for k, U in zip(inputs["k"], inputs["U"]) if len(U) != int(Fraction(k))]
    return Measure(
        margin=flint.fmpq(len(bad)),
        test="==0",
        quantities={"labels k with |U_k| != k (the k values 1/(k+1), ..., 1/(2k) of U_k)": str(bad)},
    )


R_LABELS = Relation(
    "uniformity-example-labels",
    "{a_j}_{j in U_k} = {1/(k+1), ..., 1/(2k)} (k values) assigned to the printed U_k: needs |U_k| = k",
    _labels,
    trust="counting",
)


claim(
    "ch8.lemmas.uniformity-example", **SEC, label="Lemma 12 (remark)", kind="remark", form="well-formed",
    statement="To see that the assumption of uniform boundedness is essential, let U_0 = {0}, U_1 = {1}, U_3 = {2, 3}, "
    "U_4 = {4, 5, 6}, U_5 = {7, 8, 9, 10}, .... For all k in N_0, let {a_j}_{j in U_k} = {1/(k+1), ..., 1/(2k)}.",
    checks=[
        Given(
            R_LABELS,
            {"k": list(PRINTED_BLOCKS), "U": list(PRINTED_BLOCKS.values())},
            "the printed blocks",
            instance=False,
        )
    ],
    title="The example after Lemma 12 as printed: the labels of the blocks.",
    notes="""Whether each printed U_k holds the k values assigned to it.

    U_2 is skipped: U_3 = {2, 3} has 2 elements for the 3 values 1/4, 1/5, 1/6, and U_0 = {0} one element for the empty list 1/1, ..., 1/0.  Meant: U_0 = {0}, U_k = {k(k-1)/2 + 1, ..., k(k+1)/2} (k elements) for k >= 1.""",
)


def _harmonic(b: Any, inputs: Mapping[str, Any]) -> Measure:
    K = int(Fraction(inputs["K"]))
    dev = flint.fmpq(0)
    start = 1
    for k in range(1, K + 1):  # U_k = {start, ..., start + k - 1}, a_{start + i - 1} = 1/(k + i)
        U = range(start, start + k)
        total = sum((flint.fmpq(1, k + i) for i in range(1, len(U) + 1)), flint.fmpq(0))
        H = sum((flint.fmpq(1, i) for i in range(1, 2 * k + 1)), flint.fmpq(0)) - sum(
            (flint.fmpq(1, i) for i in range(1, k + 1)), flint.fmpq(0)
        )
        dev += abs(total - H)
        start += k
    lim = sp.limit(sp.harmonic(2 * kk) - sp.harmonic(kk), kk, sp.oo)
    a_lim = sp.limit(1 / (kk + 1), kk, sp.oo)  # the largest a_j in U_k tends to 0
    ok = dev == 0 and sp.simplify(lim - sp.log(2)) == 0 and a_lim == 0
    return Measure(
        margin=flint.fmpq(0 if ok else 1),
        test="==0",
        quantities={"lim sum_{U_k} a_j": sp.sstr(lim), "lim max_{U_k} a_j": sp.sstr(a_lim), "|U_k|": "k (unbounded)"},
    )


R_HARM = Relation(
    "uniformity-example-limit",
    "with U_k of k elements: a_j -> 0, sum_{j in U_k} a_j = H_{2k} - H_k (exact, k <= K) and its limit is log 2",
    _harmonic,
    trust=f"exact rational partial sums; sympy {sp.__version__} exact limits",
)


claim(
    "ch8.lemmas.uniformity-example.corrected", **SEC, label="Lemma 12 (remark)", kind="remark", form="limit",
    statement="Corrected labels: U_0 = {0} and U_k = {k(k-1)/2 + 1, ..., k(k+1)/2} for k >= 1, {a_j}_{j in U_k} = "
    "{1/(k+1), ..., 1/(2k)}. Then (U_k) is bounded but not uniformly bounded, lim a_k = 0, and sum_{j in U_k} a_j = "
    "ln(2) + eps_{2k} - eps_k -> ln(2).",
    corrects="ch8.lemmas.uniformity-example",
    checks=[Given(R_HARM, {"K": 30}, "k = 1..30 exactly, and the limits", instance=False)],
    title="The example after Lemma 12, relabelled: block sums tend to log 2.",
    notes="Exact block sums for k = 1..30 against H_{2k} - H_k; sympy: lim (H_{2k} - H_k) = log 2 and the largest term of U_k tends to 0.",
)


# ---- Lemma 13 -----------------------------------------------------------------------------------------------------
T13_HYP = [G.H_PARTITION, G.H_A4, G.H_812, G.H_WUP]


@guarded
def _l13(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    ex = G.exact_of(b)
    qs = [G.norm_sq(P, exact=ex) for P in pr.block_products()]
    top = rmax(qs)
    return Measure(margin=1 - top, test=">0", quantities={"limsup q_k^2 (max over the period)": top}, scale=1.0)


R_L13 = Relation(
    "lemma13-periodic",
    "limsup_k q_k < 1, q_k = ||prod_{j in U_k} (I_n - mu_j A_j)||: on periodic data, the largest block norm < 1",
    _l13,
    trust=TRUST,
)
QUAD = GS.quadratic_inputs()


claim(
    "ch8.lemmas.lemma13", **SEC, label="Lemma 13", equations=("(8.12)",), kind="lemma", form="inequality",
    statement="For all k in N_0, let A_k in N^n \\ {0}, mu_k in [0, lambda_max^{-1}(A_k)] (8.12), and define q_k = "
    "||prod_{j in U_k} (I_n - mu_j A_j)||. Furthermore, assume that (mu_k A_k) is weakly ultimately positive. Then "
    "limsup_k q_k < 1.",
    reading="The statement does not introduce (U_k): it is the uniformly bounded interval partition with respect to "
    "which (mu_k A_k) is weakly ultimately positive, as in the proof of Theorem 13.  Decided on periodic data.",
    uses=(
        "ch8.lemmas.lemma11",
        "ch8.lemmas.lemma12",
        "ch8.lemmas.lemma13.proof.eigenvector",
        "ch8.lemmas.lemma13.proof.limsup",
    ),
    hypotheses=T13_HYP, checks=[Fuzzed(R_L13, QUAD)],
    title="Lemma 13: weak ultimate positivity makes the block contractions uniform.",
    notes="""As stated.

    Periodic quadratic data: rank-deficient A_k in N^n (n <= 3) with rational eigenvectors and eigenvalues from 1e-3 to 1e3, mu_k = c_k / lambda_max(A_k) with c_k = 1 (the (8.12) boundary), generic or 1e-6, blocks of 1-3 steps that excite every direction jointly, barely (two directions 1e-9 apart) on half the draws; the largest block norm over the period is below 1, the search steered toward the slowest contraction.

    The statement holds (a block of at most L maps I - M_j with 0 <= M_j <= I and sum M_j >= c I contracts: a unit vector kept at norm 1 by every factor lies in every N(M_j)); its proof does not: see the proof steps.""",
)


# ---- Lemma 13, proof ---------------------------------------------------------------------------------------------
@st.composite
def _eig_case(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 3))
    _, d, Qr = draw(S.eigen_spd(n, Fraction(0), Fraction(4)))
    d = list(d)
    if all(x == 0 for x in d):
        d[0] = Fraction(1)
    return {"d": d, "Q": Qr, "c": draw(st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True)))}


def _eig_data(inputs: Mapping[str, Any]) -> tuple[flint.fmpq_mat, list[flint.fmpq], list[flint.fmpq_mat], flint.fmpq]:
    d = [G.fq(x) for x in inputs["d"]]
    Qr = [qmat([[x] for x in q]) for q in inputs["Q"]]
    n = len(d)
    A = flint.fmpq_mat(n, n)
    for lam, q in zip(d, Qr):
        A += q * q.transpose() * lam
    return A, d, Qr, G.fq(inputs["c"])


@hypothesis("A_k in N^n \\ {0} with orthonormal eigenvectors", "eigenvalues d_i >= 0, not all 0; Q orthonormal (exact)")
def H_EIG(b: Any, inputs: Mapping[str, Any]) -> bool:
    A, d, Qr, c = _eig_data(inputs)
    n = len(d)
    orth = all((Qr[i].transpose() * Qr[j])[0, 0] == (1 if i == j else 0) for i in range(n) for j in range(n))
    return orth and all(x >= 0 for x in d) and any(x > 0 for x in d) and 0 <= c <= 1


def _eigvec(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        A, d, Qr, c = _eig_data(inputs)
        n = len(d)
        i = max(range(n), key=lambda t: d[t]) if which == "max" else min(range(n), key=lambda t: d[t])
        x = Qr[i]  # unit eigenvector for lambda_max (as printed) or lambda_min (corrected)
        mu = c / max(d)
        M = G.eye(n) - A * mu
        nrm = G.lmax(M * M)  # ||I - mu A||^2, exact: the eigenvalues (1 - mu d_i)^2 are rational
        nrm_root = max(abs(1 - mu * v) for v in d)
        assert nrm_root * nrm_root == nrm
        r = A * x * mu - x * (1 - nrm_root)
        return Measure(
            margin=G.sq(r),
            test="==0",
            quantities={"mu lambda_max": mu * max(d), "1 - ||I - mu A||": 1 - nrm_root, "||residual||^2": G.sq(r)},
        )

    return fn


R_EIG = Relation(
    "lemma13-eigenvector",
    "mu_k A_k x_k = (1 - ||I - mu_k A_k||) x_k for x_k the unit eigenvector of A_k for lambda_max(A_k)",
    _eigvec("max"),
    trust="exact rational arithmetic",
)
R_EIG_C = Relation(
    "lemma13-eigenvector-min",
    "mu_k A_k x_k = (1 - ||I - mu_k A_k||) x_k for x_k the unit eigenvector of A_k for lambda_min(A_k)",
    _eigvec("min"),
    trust="exact rational arithmetic",
)
DIAG = {
    "d": [Fraction(1), Fraction(0)],
    "Q": [[Fraction(1), Fraction(0)], [Fraction(0), Fraction(1)]],
    "c": Fraction(1),
}
H_EIG_ALL = [H_EIG]


claim(
    "ch8.lemmas.lemma13.proof.eigenvector", **SEC, label="Lemma 13 (proof)", equations=("(8.12)",),
    kind="proof step", form="equality",
    statement="For all k in N_0, let x_k be the unit eigenvector of A_k corresponding to lambda_max(A_k) ... Since "
    "mu_k A_k x_k = (1 - ||I - mu_k A_k||) x_k, ...",
    hypotheses=H_EIG_ALL,
    checks=[Given(R_EIG, DIAG, "A_k = diag(1, 0), mu_k = 1 (the (8.12) boundary)"), Fuzzed(R_EIG, _eig_case())],
    title="Lemma 13's proof: the eigenvector identity.",
    notes=r"""A_k = diag(1, 0), mu_k = 1, and fuzzed A_k in N^n \ {0} (rational orthonormal eigenvectors, singular ones included) with mu_k in [0, 1/lambda_max]: the residual of the identity, exactly.

    Under (8.12), ||I - mu_k A_k|| = 1 - mu_k lambda_min(A_k), while mu_k A_k x_k = mu_k lambda_max(A_k) x_k: the identity holds for the eigenvector of lambda_min (or when lambda_max = lambda_min), not of lambda_max.  For a rank-deficient A_k its right side is 0.""",
)


claim(
    "ch8.lemmas.lemma13.proof.eigenvector.corrected", **SEC, label="Lemma 13 (proof)", equations=("(8.12)",),
    kind="proof step", form="equality",
    statement="Corrected: with x_k the unit eigenvector of A_k for lambda_min(A_k), mu_k A_k x_k = (1 - ||I - mu_k "
    "A_k||) x_k under (8.12).",
    corrects="ch8.lemmas.lemma13.proof.eigenvector", hypotheses=H_EIG_ALL, checks=[Fuzzed(R_EIG_C, _eig_case())],
    title="Lemma 13's proof: the identity with the eigenvector of lambda_min.",
)


def _norms(pr: G.Quadratic, ex: bool) -> list[Any]:
    """``||I - mu_k A_k||`` over the period (= 1 - mu_k lambda_min(A_k) under (8.12), exact when the
    spectrum is rational)."""
    out = []
    for A, mu in zip(pr.As, pr.mus):
        m = G.lmin(A, exact=ex)
        out.append(1 - G.lift(mu) * G.lift(m) if (G.is_ball(mu) or G.is_ball(m)) else 1 - mu * m)
    return out


@guarded
def _limsup_stmt(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """The step in its context: IF limsup q_k = 1 (the supposition) THEN limsup(1 - ||I - mu_k A_k||) = 0."""
    pr = G.quadratic(inputs)
    ex = G.exact_of(b)
    top = rmax(G.norm_sq(P, exact=ex) for P in pr.block_products())
    if G.below(top, 1):  # the supposition fails: the implication holds
        return Measure(margin=1 - top, test=">0", quantities={"limsup q_k^2": top, "supposition": "false"})
    a = _norms(pr, ex)
    return Measure(margin=1 - rmin(a), test="==0", quantities={"limsup q_k^2": top, "supposition": "true"})


@guarded
def _limsup_just(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """The inference: limsup ||I - mu_k A_k|| = 1  =>  limsup (1 - ||I - mu_k A_k||) = 0."""
    pr = G.quadratic(inputs)
    a = _norms(pr, G.exact_of(b))
    top = rmax(a)
    if G.below(top, 1):  # the premise fails: the implication holds
        return Measure(margin=1 - top, test=">0", quantities={"limsup ||I - mu A||": top, "premise": "false"})
    low = rmin(a)
    return Measure(
        margin=1 - low,
        test="==0",
        quantities={"limsup ||I - mu A||": top, "limsup (1 - ||I - mu A||) = 1 - liminf ||I - mu A||": 1 - low},
    )


R_LS_STMT = Relation(
    "lemma13-limsup-in-context",
    "under the supposition limsup q_k = 1 of the proof: limsup_k (1 - ||I_n - mu_k A_k||) = 0",
    _limsup_stmt,
    trust=TRUST,
)
R_LS_JUST = Relation(
    "lemma13-limsup-inference",
    "limsup_k ||I_n - mu_k A_k|| = 1 implies limsup_k (1 - ||I_n - mu_k A_k||) = 0 (the inference as written)",
    _limsup_just,
    trust=TRUST,
)


@st.composite
def _mixed(draw: Any) -> dict[str, Any]:
    """Periodic data where some costs are singular (||I - mu A|| = 1) and others nonsingular (< 1)."""
    n = draw(st.integers(2, 3))
    _, _, Qr = draw(S.eigen_spd(n, Fraction(1), Fraction(2)))
    As = []
    sing = [[sum((Qr[i][a] * Qr[i][c] for i in range(n - 1)), Fraction(0)) for c in range(n)] for a in range(n)]
    As.append(sing)
    d = [draw(S.interval(0, 1, hi_closed=True)) or Fraction(1, 2) for _ in range(n)]
    As.append([[sum((d[i] * Qr[i][a] * Qr[i][c] for i in range(n)), Fraction(0)) for c in range(n)] for a in range(n)])
    return {
        "As": As,
        "cs": [Fraction(1), draw(st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True)))],
        "L": 2,
    }


MIXED_GIVEN = {
    "As": [[[1, 0], [0, 0]], [[1, 0], [0, 1]]],
    "cs": [Fraction(1), Fraction(1, 2)],
    "L": 2,
}


claim(
    "ch8.lemmas.lemma13.proof.limsup", **SEC, label="Lemma 13 (proof)", kind="proof step", form="statement",
    statement="Hence, suppose for contradiction that limsup q_k = 1. From Lemma 11, it follows that limsup ||I_n - mu_k "
    "A_k|| = 1, and thus limsup (1 - ||I_n - mu_k A_k||) = 0.",
    reading="The display is derived under the supposition, which never holds under the lemma's hypotheses (the lemma "
    "is true): in its context it holds vacuously.  The inference 'and thus' is decided on its own premise: "
    "limsup a_k = 1 gives liminf (1 - a_k) = 0, not limsup.",
    hypotheses=T13_HYP,
    checks=[
        Fuzzed(R_LS_STMT, QUAD),
        Given(
            R_LS_JUST, MIXED_GIVEN, "A = diag(1, 0), mu = 1; A = I, mu = 1/2; blocks {2k, 2k+1}", role="justification"
        ),
        Fuzzed(R_LS_JUST, _mixed(), role="justification"),
    ],
    title="Lemma 13's proof: from a limsup of norms to a limsup of their complements.",
    notes="""As stated.

    In context (statement): on the periodic data of Lemma 13 the supposition limsup q_k = 1 fails, so the step holds; the inference (justification): on periodic data inside the lemma's hypotheses with singular and nonsingular costs alternating, limsup ||I - mu_k A_k|| = 1 while limsup (1 - ||I - mu_k A_k||) = 1 - liminf ||I - mu_k A_k|| > 0.

    limsup (1 - a_k) = 1 - liminf a_k.  The argument can be repaired along the blocks where q_k -> 1 (Lemma 11 applied to that subsequence gives ||I - mu_j A_j|| -> 1 for j in those blocks), which is what the contradiction needs.""",
)
