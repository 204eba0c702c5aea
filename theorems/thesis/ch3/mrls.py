"""Theorem 3.1 (MRLS), section 3.5: alpha_bar in (0, 1), (3.15), and the scalar steps of its proof.

Every displayed identity or inequality of the proof is its own claim, written from the printed
text; a chain ``a = b < c = d`` is checked link by link, so a false link shows even when the
chain's conclusion holds.  The matrix steps and (3.19) are in :mod:`theorems.thesis.ch3.mrls.covariance`.

Theorem 3.1 (MRLS): the matrix steps (3.25)-(3.28), (3.33)-(3.35), the two inductions, and (3.19).

The recursion (3.18) is written here from the printed text over a number backend; each fuzzed
case is an exact input (rational P_0, regressors, eps_k) decided with Arb balls, eigenvalue
enclosures included.  Strategies reach P_0 at both ends of (3.16), regressors that are zero,
rank-deficient, tiny or huge, eps_k tiny and huge, alpha near alpha_bar and gamma = 1.
"""

from __future__ import annotations

from theorems.engine.claims import claim
from theorems.engine.sources import Computed, Proved, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import (
    MRLS_H,
    MRLS_V,
    SIGMA_0,
    SIGMA_A,
    band_hypothesis,
    declared,
    gamma,
    pd_hypothesis,
    positive_entries,
)
from theorems.thesis.ch3._mrls import (
    A_CHAIN,
    A_CHAIN_HEAD,
    A_POS,
    A_POS_C,
    A_TAIL,
    AB_UNIT,
    CONCAVE,
    DEN_POS,
    F_ENDS,
    F_ENDS_C,
    F_ORDER,
    F_ORDER_C,
    GF_CHAIN,
    H_A,
    H_MU,
    H_PRE,
    NAMES,
    NUM_CHAIN,
    NUM_CORR,
    NUM_POS,
    PARAMS,
    PARAMS_A,
    POSNUM,
    R319,
    R328,
    R334,
    R335A,
    R335B,
    R_GPSD,
    R_UP,
    ROOT_BELOW_G,
    S315,
    S320,
    S324,
    S330,
    S_CHAIN,
    S_FINAL,
    SDEC,
    SQRT_CHAIN,
    SQRT_CORR,
    THM,
    UPPER_CORE,
    _mu_strategy,
    _p_strategy,
    b_,
    check_3_28,
    check_3_33_3_35,
    check_covariance_bounds,
    check_upper_induction,
)

claim(
    "ch3.mrls.proof.root-below-g", **THM, hypotheses=H_PRE, equations=("(3.12)", "(3.13)"), kind="proof step",
    form="inequality",
    statement="(3.12) implies (1-gamma)^2 + 4 beta delta = 1 - 2gamma + gamma^2 + 4 beta delta "
    "< 1 - 2gamma + gamma^2 + 3 - 2gamma = (2 - gamma)^2.",
    checks=[Proved(s, PARAMS) for s in ROOT_BELOW_G], title="First display of the proof that alpha_bar in (0, 1).",
)


claim(
    "ch3.mrls.proof.numerator-positive", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality", statement="Hence, the numerator of (3.13) is positive.",
    uses=("ch3.mrls.proof.root-below-g",), checks=[Proved(NUM_POS, PARAMS)],
    title="The numerator of (3.13) is positive.",
)


claim(
    "ch3.mrls.proof.sqrt-chain", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality",
    statement="Since 1 <= gamma < 3/2, 1 <= sqrt(1 + 2(gamma - 1)(2 - gamma)) = sqrt((2 - gamma)^2 + (1 - gamma)^2) "
    "< 2 - gamma + sqrt((1 - gamma)^2 + 4 beta delta).",
    checks=[Proved(s, PARAMS) for s in SQRT_CHAIN], title="Second display of the proof that alpha_bar in (0, 1).",
    notes="""Each link; the middle equality is searched for a counterexample.

    1 + 2(g-1)(2-g) = -3 + 6g - 2g^2 but (2-g)^2 + (1-g)^2 = 5 - 6g + 2g^2: they agree only at g = 1 (and 2).  For g in (1, 3/2) the middle equality is false and sqrt((2-g)^2 + (1-g)^2) < 1.""",
)


claim(
    "ch3.mrls.proof.sqrt-chain.corrected", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality",
    statement="Corrected: 2 - gamma + sqrt((1 - gamma)^2 + 4 beta delta) > 1, because "
    "sqrt((1 - gamma)^2 + 4 beta delta) > |1 - gamma| = gamma - 1 when beta delta > 0 (the chain's conclusion, "
    "which is all the proof uses).",
    corrects="ch3.mrls.proof.sqrt-chain", checks=[Proved(SQRT_CORR, PARAMS)],
    title="What the second display needs, proved directly.",
)


claim(
    "ch3.mrls.proof.g-minus-f-below-1", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality",
    statement="Since 2 - gamma - f > 0 and 2 - gamma + f > 1: 2 - gamma - f < (2 - gamma - f)(2 - gamma + f) "
    "= (2 - gamma)^2 - (1 - gamma)^2 - 4 beta delta = 1 - (2 gamma - 2 + 4 beta delta) < 1, with "
    "f = sqrt((1 - gamma)^2 + 4 beta delta).",
    uses=("ch3.mrls.proof.root-below-g", "ch3.mrls.proof.sqrt-chain"), checks=[Proved(s, PARAMS) for s in GF_CHAIN],
    title="Third display of the proof that alpha_bar in (0, 1).",
)


claim(
    "ch3.mrls.proof.denominator-positive", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality", statement="Hence, the denominator of (3.13) is positive and therefore alpha_bar > 0.",
    uses=("ch3.mrls.proof.g-minus-f-below-1", "ch3.mrls.proof.numerator-positive"),
    checks=[Proved(s, PARAMS) for s in DEN_POS], title="Denominator of (3.13) positive, alpha_bar > 0.",
)


claim(
    "ch3.mrls.proof.numerator-chain", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality",
    statement="2[sqrt((1-gamma)^2 + 4 beta delta)(2 - gamma - sqrt(...)) + gamma - 1] = -(2 - gamma - sqrt(...))^2 "
    "+ (2 - gamma)^2 - (1 - gamma)^2 - 4 beta delta + gamma - 1 = 1 - 2(gamma - 1) + (gamma - 1)^2 - (gamma - 1)^2 "
    "- 4 beta delta + gamma - 1 - (2 - gamma - sqrt(...))^2 = 1 - (gamma - 1) - 4 beta delta - (2 - gamma - sqrt(...))^2 "
    "< 1 - (2 - gamma - sqrt(...))^2; hence alpha_bar < 1.",
    checks=[Proved(s, PARAMS) for s in NUM_CHAIN],
    title="Fourth display: numerator of (3.13) below its denominator.",
    notes="The first equality drops a term gamma - 1: 2f(g - f) = -(g - f)^2 + g^2 - f^2, so the right side should end in + 2(gamma - 1).  The conclusion survives: the numerator equals 1 - 4 beta delta - (g - f)^2.",
)


claim(
    "ch3.mrls.proof.numerator-chain.corrected", **THM, hypotheses=H_PRE, equations=("(3.13)",), kind="proof step",
    form="inequality",
    statement="Corrected: 2[f(2 - gamma - f) + gamma - 1] = 1 - 4 beta delta - (2 - gamma - f)^2 < 1 - (2 - gamma - f)^2, "
    "f = sqrt((1 - gamma)^2 + 4 beta delta); hence alpha_bar < 1.",
    corrects="ch3.mrls.proof.numerator-chain", checks=[Proved(s, PARAMS) for s in NUM_CORR],
    title="The numerator of (3.13), computed correctly.",
)


claim(
    "ch3.mrls.alpha-bar-in-unit", **THM, hypotheses=H_PRE, equations=("(3.12)", "(3.13)"), kind="theorem",
    form="inequality",
    statement="Let beta, delta > 0, gamma in [1, 3/2), assume (3.12) gamma + 2 beta delta < 3/2, define alpha_bar "
    "by (3.13). Then alpha_bar in (0, 1).",
    uses=(
        "ch3.mrls.proof.root-below-g",
        "ch3.mrls.proof.numerator-positive",
        "ch3.mrls.proof.sqrt-chain",
        "ch3.mrls.proof.g-minus-f-below-1",
        "ch3.mrls.proof.denominator-positive",
        "ch3.mrls.proof.numerator-chain",
    ),
    checks=[Proved(s, PARAMS) for s in AB_UNIT], title="alpha_bar in (0, 1).",
    notes="z3 on both inequalities; fuzz with gamma = 1 and near 3/2.",
)


claim(
    "ch3.mrls.proof.3-20", **THM, hypotheses=H_A, equations=("(3.20)",), kind="proof step", form="inequality",
    statement="Since beta > 0 and delta > 0, |gamma - alpha - 1| < sqrt((gamma - alpha - 1)^2 + 4 beta delta) (3.20), "
    "and thus gamma - alpha - 1 + sqrt((gamma - alpha - 1)^2 + 4 beta delta) > 0.",
    checks=[Proved(s, PARAMS_A) for s in S320], title="(3.20) and sigma(alpha) > 0.",
)


claim(
    "ch3.mrls.proof.sigma-decreasing", **THM, hypotheses=H_A, equations=("(3.14)",), kind="proof step",
    form="inequality",
    statement="Since alpha > 0, gamma - alpha - 1 + sqrt((gamma - alpha - 1)^2 + 4 beta delta) < gamma - 1 "
    "+ sqrt((gamma - 1)^2 + 4 beta delta), hence sigma(alpha) < sigma(0).",
    checks=[Proved(s, PARAMS_A) for s in SDEC], title="sigma(alpha) < sigma(0).",
)


claim(
    "ch3.mrls.proof.positive-numbers", **THM, hypotheses=H_PRE, equations=("(3.21)", "(3.22)", "(3.23)"),
    kind="proof step", form="inequality",
    statement="Define the positive numbers b = gamma - 1, c = 4 beta delta (3.21), f = sqrt(b^2 + c) (3.22), "
    "g = 1 - b = 2 - gamma (3.23).",
    checks=[Proved(s, PARAMS) for s in POSNUM], title="b, c, f, g are positive.",
    notes="gamma = 1 is allowed by the theorem, and then b = 0: 'positive' holds only as nonnegative.  The proof does not use b > 0.",
)


claim(
    "ch3.mrls.proof.positive-numbers.corrected", **THM, hypotheses=H_PRE, equations=("(3.21)", "(3.22)", "(3.23)"),
    kind="proof step", form="inequality", statement="Corrected: b = gamma - 1 >= 0 and c, f, g > 0.",
    corrects="ch3.mrls.proof.positive-numbers",
    checks=[
        Proved(Statement("b>=0", "b = gamma - 1 >= 0", MRLS_V, MRLS_H, rel(b_, ">=", 0)), PARAMS),
        *[Proved(s, PARAMS) for s in POSNUM[1:]],
    ],
    title="b >= 0, c, f, g > 0.",
)


claim(
    "ch3.mrls.proof.3-24", **THM, hypotheses=H_PRE, equations=("(3.24)",), kind="proof step", form="identity",
    statement="alpha_bar = 2[f(g - f) + b] / (1 - (g - f)^2)  (3.24).", checks=[Proved(S324, PARAMS)],
    title="(3.24) restates (3.13) in b, c, f, g.",
)


claim(
    "ch3.mrls.proof.alpha-chain", **THM, hypotheses=H_A, equations=("(3.24)",), kind="proof step",
    form="inequality",
    statement="Since alpha < alpha_bar and g - f < 1, 0 < 2[f(g - f) + b] - alpha[1 - (g - f)^2]. Hence 0 < 2 alpha "
    "[f(g - f) + b] - alpha^2 [1 - (g - f)^2] = ... = [alpha g + (1 - alpha) f - sqrt((b - alpha)^2 + c)] "
    "[alpha g + (1 - alpha) f + sqrt((b - alpha)^2 + c)]; since alpha < 1 the second factor is positive.",
    uses=("ch3.mrls.proof.g-minus-f-below-1", "ch3.mrls.proof.3-24"),
    checks=[Proved(A_CHAIN_HEAD, PARAMS_A), *[Proved(s, PARAMS_A) for s in A_CHAIN], Proved(A_TAIL, PARAMS_A)],
    title="The display that turns alpha < alpha_bar into a product of two factors.",
)


claim(
    "ch3.mrls.proof.sigma-chain", **THM, hypotheses=H_A, equations=("(3.14)", "(3.15)"), kind="proof step",
    form="inequality",
    statement="Therefore 0 < alpha g + (1 - alpha) f - sqrt((b - alpha)^2 + c) = ... = (1 - alpha)[b + sqrt(b^2 + c)] "
    "- [b - alpha + sqrt((b - alpha)^2 + c)]. Hence sigma(alpha) = (b - alpha + sqrt(...))/(2 delta) < (1 - alpha) "
    "(b + sqrt(b^2 + c))/(2 delta) = (1 - alpha) sigma(0).",
    uses=("ch3.mrls.proof.alpha-chain",),
    checks=[*[Proved(s, PARAMS_A) for s in S_CHAIN], *[Proved(s, PARAMS_A) for s in S_FINAL]],
    title="The last two displays of the proof of (3.15).",
)


claim(
    "ch3.mrls.sigma-bounds", **THM, hypotheses=H_A, equations=("(3.14)", "(3.15)"), kind="theorem",
    form="inequality",
    statement="Let alpha in (0, alpha_bar) and define sigma(alpha) by (3.14). Then 0 < sigma(alpha) < (1 - alpha) "
    "sigma(0) < sigma(0) (3.15).",
    uses=(
        "ch3.mrls.alpha-bar-in-unit",
        "ch3.mrls.proof.3-20",
        "ch3.mrls.proof.sigma-decreasing",
        "ch3.mrls.proof.positive-numbers",
        "ch3.mrls.proof.3-24",
        "ch3.mrls.proof.alpha-chain",
        "ch3.mrls.proof.sigma-chain",
    ),
    checks=[Proved(s, PARAMS_A) for s in S315], title="(3.15).",
    notes="z3 on each inequality; fuzz with alpha near alpha_bar.",
)


claim(
    "ch3.mrls.proof.3-30", **THM, hypotheses=H_A, equations=("(3.18)", "(3.29)", "(3.30)", "(3.31)"),
    kind="proof step", form="identity",
    statement="With a = 1 - sqrt((1 - gamma)^2 + 4 beta delta) (3.29): P_k - sigma(0) I = a (P_{k-1} - sigma(0) I) "
    "- delta (P_{k-1} - sigma(0) I)^2 - alpha G_{k-1} (3.30), G_{k-1} as in (3.31).",
    reading="Both sides are polynomials in the one matrix P_{k-1} (which commutes with I) plus the same multiple of "
    "G_{k-1}; the matrix identity is therefore the scalar identity in p = P_{k-1} and G, which is what is checked.",
    checks=[Proved(S330, _p_strategy())], title="(3.30): the update (3.18) shifted by sigma(0).",
    notes="sympy identity in p and G with the root as a symbol; fuzz in Arb.",
)


claim(
    "ch3.mrls.proof.a-positive", **THM, hypotheses=H_PRE, equations=("(3.12)", "(3.29)"), kind="proof step",
    form="inequality",
    statement="From (3.12), (gamma - 1)^2 + 4 beta delta = gamma^2 - 4 gamma + 1 + 2 gamma + 4 beta delta < (gamma - 2)^2 "
    "< 1, and thus sqrt((gamma - 1)^2 + 4 beta delta) < 1, which implies a > 0.",
    checks=[*[Proved(s, PARAMS) for s in A_POS], Proved(A_POS_C, PARAMS)], title="The sign of a (3.29).",
    notes="At gamma = 1, which the theorem allows, (gamma - 2)^2 = 1: the last link '< 1' fails (margin 0).  The conclusion holds because the first inequality is strict.",
)


claim(
    "ch3.mrls.proof.a-positive.corrected", **THM, hypotheses=H_PRE, equations=("(3.12)", "(3.29)"),
    kind="proof step", form="inequality",
    statement="Corrected: (gamma - 1)^2 + 4 beta delta < (gamma - 2)^2 <= 1, hence a > 0.",
    corrects="ch3.mrls.proof.a-positive",
    checks=[
        Proved(A_POS[0], PARAMS),
        Proved(A_POS[1], PARAMS),
        Proved(
            Statement("a-positive-corrected.link3", "(gamma-2)^2 <= 1", MRLS_V, MRLS_H, rel((gamma - 2) ** 2, "<=", 1)),
            PARAMS,
        ),
        Proved(A_POS_C, PARAMS),
    ],
    title="The sign of a with the boundary gamma = 1 included.",
)


claim(
    "ch3.mrls.proof.f-endpoints", **THM, hypotheses=H_A, equations=("(3.32)",), kind="proof step", form="equality",
    statement="f(sigma(0)) = sigma(0) and f(sigma(alpha)) = (1 - alpha) sigma(alpha), f as in (3.32).",
    checks=[Proved(s, PARAMS_A) for s in F_ENDS],
    title="The values of f (3.32) at the ends of [sigma(alpha), sigma(0)].",
    notes="""Both equalities searched for counterexamples; sympy tries to prove them.

    sigma(0) is the fixed point of gamma mu + beta - delta mu^2, so f(sigma(0)) = (1 - alpha) sigma(0); sigma(alpha) is the fixed point of f itself, so f(sigma(alpha)) = sigma(alpha).  The printed values are swapped.""",
)


claim(
    "ch3.mrls.proof.f-endpoints.corrected", **THM, hypotheses=H_A, equations=("(3.32)",), kind="proof step",
    form="equality", statement="Corrected: f(sigma(0)) = (1 - alpha) sigma(0) and f(sigma(alpha)) = sigma(alpha).",
    corrects="ch3.mrls.proof.f-endpoints", checks=[Proved(s, PARAMS_A) for s in F_ENDS_C],
    title="The values of f at the ends, computed.",
)


claim(
    "ch3.mrls.proof.f-order", **THM, hypotheses=H_A, equations=("(3.32)", "(3.15)"), kind="proof step",
    form="inequality",
    statement="Since f(sigma(0)) = sigma(0), f(sigma(alpha)) = (1 - alpha) sigma(alpha), and sigma(alpha) < (1 - alpha) "
    "sigma(0), it follows that f(sigma(0)) < f(sigma(alpha)) and thus sigma(alpha) is the unique minimizer of f over "
    "[sigma(alpha), sigma(0)].",
    uses=("ch3.mrls.proof.f-endpoints", "ch3.mrls.sigma-bounds"), checks=[Proved(F_ORDER, PARAMS_A)],
    title="Which end of the interval minimises f.",
    notes="""The inequality f(sigma(0)) < f(sigma(alpha)) searched for counterexamples.

    With the correct values the order is reversed: f(sigma(alpha)) = sigma(alpha) < (1 - alpha) sigma(0) = f(sigma(0)), which is what makes sigma(alpha) the minimiser.  (With the printed values the printed inequality would not follow from (3.15) either.)""",
)


claim(
    "ch3.mrls.proof.f-order.corrected", **THM, hypotheses=H_A, equations=("(3.32)", "(3.15)"), kind="proof step",
    form="inequality",
    statement="Corrected: f(sigma(alpha)) = sigma(alpha) < (1 - alpha) sigma(0) = f(sigma(0)), so sigma(alpha) is the "
    "unique minimiser of f over [sigma(alpha), sigma(0)].",
    corrects="ch3.mrls.proof.f-order", uses=("ch3.mrls.proof.f-endpoints.corrected", "ch3.mrls.sigma-bounds"),
    checks=[Proved(F_ORDER_C, PARAMS_A)], title="The minimiser of f, with the correct end values.",
)


claim(
    "ch3.mrls.proof.concavity", **THM, hypotheses=list(declared(H_MU)), equations=("(3.32)", "(3.35)"),
    kind="proof step", form="inequality",
    statement="Since f is concave, its unique stationary point is its maximizer, and thus the minimizer of f over "
    "[sigma(alpha), sigma(0)] is either sigma(alpha) or sigma(0); with the end values, min f = sigma(alpha) there.",
    uses=("ch3.mrls.proof.f-order",), checks=[Proved(s, _mu_strategy()) for s in CONCAVE],
    title="The concavity argument: min of f on the interval is at an end, and equals sigma(alpha).",
    notes="""mu = sigma(alpha) + t (sigma(0) - sigma(alpha)), t in [0, 1].

    z3 on both statements; fuzz with t = 0, 1 and near them.""",
)


claim(
    "ch3.mrls.proof.3-28", **THM, equations=("(3.25)", "(3.26)", "(3.27)", "(3.28)"), kind="proof step",
    form="inequality",
    statement="For P_k positive semidefinite and eps_k > 0, M_k (3.25) = (3.26) is positive semidefinite, so is N_k "
    "(3.27), and the Schur complement gives P_k phi(k)^T [eps_k + phi(k) P_k phi(k)^T]^{-1} phi(k) P_k <= P_k (3.28).",
    reading="(3.28) prints [eps_k + phi P phi^T]; with p >= 2 outputs the scalar eps_k stands for eps_k I as in (3.17).",
    hypotheses=[
        band_hypothesis("P_k positive semidefinite", "P_k >= 0", "P", None, None),
        positive_entries("eps_k > 0", "eps"),
    ],
    relations=(R328, R_GPSD),
    checks=[Computed(check_3_28, trust="Arb balls from exact inputs with rigorous eigenvalue enclosures.")],
    title="(3.28): the gain term G_k lies between 0 and P_k.",
    notes="P_k >= 0, eps_k > 0 imply G_k = P_k phi^T [eps_k I + phi P_k phi^T]^{-1} phi P_k <= P_k; also G_k >= 0.",
)


claim(
    "ch3.mrls.proof.upper-induction", **THM, equations=("(3.16)", "(3.29)", "(3.30)"), kind="proof step",
    form="inequality",
    statement="Let k >= 1. By (3.16), P_0 <= sigma(0) I. Suppose that P_{k-1} <= sigma(0) I. Since a is positive, it "
    "follows from P_{k-1} <= sigma(0) I and (3.30) that P_k - sigma(0) I <= 0.",
    reading="P_{k-1} is a state of the MRLS recursion from a positive-definite P_0 (3.16): positive semidefinite (the "
    "proof's (3.28) supposes it, and the lower-bound induction gives P_{k-1} >= sigma(alpha) I > 0). The step uses "
    "G_{k-1} >= 0, which (3.28) gives for such P_{k-1}.",
    uses=("ch3.mrls.proof.3-30", "ch3.mrls.proof.a-positive", "ch3.mrls.proof.3-28"),
    hypotheses=[
        *H_A,
        band_hypothesis(
            "induction hypothesis P_{k-1} <= sigma(0) I",
            "P_{k-1} <= sigma(0) I",
            "P",
            None,
            SIGMA_0,
            params=NAMES,
            relations=("upper-induction",),
        ),
        band_hypothesis(
            "P_{k-1} positive semidefinite (reachable: P_0 > 0 by (3.16), P_{k-1} >= sigma(alpha) I by the lower induction)",
            "P_{k-1} >= 0",
            "P",
            None,
            None,
            relations=("upper-induction",),
        ),
        positive_entries("eps_k > 0", "eps", relations=("upper-induction",)),
    ],
    relations=(R_UP, UPPER_CORE.relation()),
    checks=[Computed(check_upper_induction, trust="Arb balls and eigenvalue enclosures (matrix fuzz); z3 nlsat (scalar core, a lemma); the spectral mapping of a polynomial in one symmetric matrix (stated, not machine-checked).")],
    title="The upper-bound induction step, on the states the recursion reaches.",
    notes="""P_{k-1} <= sigma(0) I and (3.30) with a > 0 give P_k <= sigma(0) I.

    An earlier version refuted the step on an indefinite P_{k-1} (where -alpha G_{k-1} can be positive and
    unbounded).  No state of the recursion is indefinite: P_0 > 0 by (3.16) and the lower-bound induction keeps
    P_{k-1} >= sigma(alpha) I, so the witness was outside what the thesis allows (rule 1).  The argument is terse --
    it needs G_{k-1} >= 0, i.e. the two inductions run jointly -- but it holds on every reachable state.""",
)


claim(
    "ch3.mrls.proof.3-33-3-35", **THM, equations=("(3.31)", "(3.32)", "(3.33)", "(3.34)", "(3.35)"),
    kind="proof step", form="inequality",
    statement="Since P_{k-1} is positive definite, P_{k-1} >= G_{k-1}, and thus P_k = gamma P_{k-1} - alpha G_{k-1} + "
    "beta I - delta P_{k-1}^2 (3.33) >= (gamma - alpha) P_{k-1} + beta I - delta P_{k-1}^2 (3.34); since spec(P_{k-1}) "
    "is in [sigma(alpha), sigma(0)], min_{[sigma(alpha), sigma(0)]} f <= min_{spec(P_{k-1})} f <= lambda_min(P_k) (3.35).",
    uses=("ch3.mrls.proof.3-28",),
    hypotheses=[
        *H_A,
        pd_hypothesis("P_{k-1} positive definite", "P", relations=("3.34",)),
        band_hypothesis(
            "sigma(alpha) I <= P_{k-1} <= sigma(0) I (the induction hypotheses)",
            "sigma(alpha) I <= P_{k-1} <= sigma(0) I",
            "P",
            SIGMA_A,
            SIGMA_0,
            params=NAMES,
            relations=("3.35-right", "3.35-left"),
        ),
        positive_entries("eps_k > 0", "eps"),
    ],
    relations=(R334, R335A, R335B),
    checks=[Computed(check_3_33_3_35, trust="Arb balls and rigorous eigenvalue enclosures.")],
    title="(3.33)-(3.35): the lower-bound step reduced to the scalar function f (3.32).",
    notes="(3.33), (3.34) and both inequalities of (3.35), as printed.",
)


claim(
    "ch3.mrls.covariance-bounds", **THM, equations=("(3.16)", "(3.17)", "(3.18)", "(3.19)"), kind="theorem",
    form="inequality",
    statement="Let theta_0, P_0 with P_0 positive definite satisfying sigma(alpha) I <= P_0 <= sigma(0) I (3.16); for "
    "all k >= 0 let eps_k, eta_k > 0, y(k) in R^p, phi(k) in R^{p x n}, and consider (3.17), (3.18). Then for all "
    "k >= 1, sigma(alpha) I <= P_k <= sigma(0) I (3.19).",
    reading="eta_k and y(k) do not enter (3.18), so the covariance recursion is fuzzed alone.",
    uses=(
        "ch3.mrls.sigma-bounds",
        "ch3.mrls.proof.3-28",
        "ch3.mrls.proof.upper-induction",
        "ch3.mrls.proof.3-33-3-35",
        "ch3.mrls.proof.concavity",
        "ch3.mrls.proof.f-endpoints",
        "ch3.mrls.proof.f-order",
    ),
    hypotheses=[
        *H_A,
        band_hypothesis(
            "(3.16) P_0 positive definite, sigma(alpha) I <= P_0 <= sigma(0) I",
            "sigma(alpha) I <= P_0 <= sigma(0) I  (3.16)",
            "P0",
            SIGMA_A,
            SIGMA_0,
            params=NAMES,
        ),
        positive_entries("eps_k > 0", "epss"),
    ],
    relations=(R319,),
    checks=[Computed(check_covariance_bounds, trust="Arb balls from exact inputs, rigorous eigenvalue enclosures. Supported, never proved: the scalar core of each induction step is proved by z3 (see the corrected proof steps it rests on).")],
    title="(3.19): the MRLS covariance stays in [sigma(alpha), sigma(0)].",
    notes="Under (3.12), alpha in (0, alpha_bar) and (3.16), sigma(alpha) I <= P_k <= sigma(0) I for all k >= 1.",
)
