"""Theorem 3.1 (MRLS), section 3.5: alpha_bar in (0, 1), (3.15), and the scalar steps of its proof.

Every displayed identity or inequality of the proof is its own claim, written from the printed
text; a chain ``a = b < c = d`` is checked link by link, so a false link shows even when the
chain's conclusion holds.  The matrix steps and (3.19) are in :mod:`theorems.thesis.ch3.mrls.covariance`.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from theorems.engine.claims import claim
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import (
    ALPHA_BAR,
    MRLS_H,
    MRLS_HA,
    MRLS_V,
    MRLS_VA,
    SIGMA_0,
    SIGMA_A,
    R,
    alpha,
    beta,
    declared,
    delta,
    gamma,
    mrls_params,
    mu,
)
from theorems.engine.sources import Proved, chain, rel

THM = {"chapter": 3, "section": "3.5", "label": "Theorem 3.1 (MRLS)"}
#: the hypotheses of Theorem 3.1 (MRLS) before alpha is chosen (beta, delta > 0, gamma in [1, 3/2), (3.12)), and
#: with alpha in (0, alpha_bar): declared on every claim, so no witness leaves them
H_PRE = list(declared(MRLS_H))
H_A = list(declared(MRLS_HA))
PARAMS = mrls_params(with_alpha=False)
PARAMS_A = mrls_params(with_alpha=True)

# the printed proof writes the root both as sqrt((1-gamma)^2 + 4 beta delta) and with (gamma-1)^2
Fp = sp.sqrt((1 - gamma) ** 2 + 4 * beta * delta)
bd = beta * delta
# (3.21)-(3.23)
b_, c_, f_, g_ = gamma - 1, 4 * bd, sp.sqrt((gamma - 1) ** 2 + 4 * bd), 2 - gamma
s_ = sp.sqrt((b_ - alpha) ** 2 + c_)


# ---- alpha_bar in (0, 1) ---------------------------------------------------------------------
ROOT_BELOW_G = chain(
    "root-below-g",
    "(1-gamma)^2 + 4 beta delta = 1 - 2 gamma + gamma^2 + 4 beta delta < 1 - 2 gamma + gamma^2 + 3 - 2 gamma = (2-gamma)^2",
    MRLS_V,
    MRLS_H,
    [
        (1 - gamma) ** 2 + 4 * bd,
        1 - 2 * gamma + gamma**2 + 4 * bd,
        1 - 2 * gamma + gamma**2 + 3 - 2 * gamma,
        (2 - gamma) ** 2,
    ],
    ["=", "<", "="],
)


@claim(
    "ch3.mrls.proof.root-below-g",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.12)", "(3.13)"),
    kind="proof step",
    form="inequality",
    statement="(3.12) implies (1-gamma)^2 + 4 beta delta = 1 - 2gamma + gamma^2 + 4 beta delta "
    "< 1 - 2gamma + gamma^2 + 3 - 2gamma = (2 - gamma)^2.",
    checks=[Proved(s, PARAMS) for s in ROOT_BELOW_G],
)
def check_proof_root_below_g(ctx: Any) -> Any:
    """First display of the proof that alpha_bar in (0, 1).

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


NUM_POS = Statement(
    "numerator-positive",
    "numerator of (3.13) > 0",
    MRLS_V,
    MRLS_H,
    rel(2 * (f_ * (2 - gamma - f_) + gamma - 1), ">", 0),
)


@claim(
    "ch3.mrls.proof.numerator-positive",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="Hence, the numerator of (3.13) is positive.",
    uses=("ch3.mrls.proof.root-below-g",),
    checks=[Proved(NUM_POS, PARAMS)],
)
def check_proof_numerator_positive(ctx: Any) -> Any:
    """The numerator of (3.13) is positive.

    Statement
    ---------
    As printed.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


SQRT_CHAIN = chain(
    "sqrt-chain",
    "1 <= sqrt(1 + 2(gamma-1)(2-gamma)) = sqrt((2-gamma)^2 + (1-gamma)^2) < 2 - gamma + sqrt((1-gamma)^2 + 4 beta delta)",
    MRLS_V,
    MRLS_H,
    [
        sp.Integer(1),
        sp.sqrt(1 + 2 * (gamma - 1) * (2 - gamma)),
        sp.sqrt((2 - gamma) ** 2 + (1 - gamma) ** 2),
        2 - gamma + Fp,
    ],
    ["<=", "=", "<"],
)


@claim(
    "ch3.mrls.proof.sqrt-chain",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="Since 1 <= gamma < 3/2, 1 <= sqrt(1 + 2(gamma - 1)(2 - gamma)) = sqrt((2 - gamma)^2 + (1 - gamma)^2) "
    "< 2 - gamma + sqrt((1 - gamma)^2 + 4 beta delta).",
    checks=[Proved(s, PARAMS) for s in SQRT_CHAIN],
)
def check_proof_sqrt_chain(ctx: Any) -> Any:
    """Second display of the proof that alpha_bar in (0, 1).

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link; the middle equality is searched for a counterexample.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.

    Notes
    -----
    1 + 2(g-1)(2-g) = -3 + 6g - 2g^2 but (2-g)^2 + (1-g)^2 = 5 - 6g + 2g^2: they agree only at g = 1 (and 2).  For g in (1, 3/2) the middle equality is false and sqrt((2-g)^2 + (1-g)^2) < 1.
    """


SQRT_CORR = Statement(
    "sqrt-chain-corrected",
    "2 - gamma + sqrt((1-gamma)^2 + 4 beta delta) > 1",
    MRLS_V,
    MRLS_H,
    rel(2 - gamma + Fp, ">", 1),
)


@claim(
    "ch3.mrls.proof.sqrt-chain.corrected",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="Corrected: 2 - gamma + sqrt((1 - gamma)^2 + 4 beta delta) > 1, because "
    "sqrt((1 - gamma)^2 + 4 beta delta) > |1 - gamma| = gamma - 1 when beta delta > 0 (the chain's conclusion, "
    "which is all the proof uses).",
    corrects="ch3.mrls.proof.sqrt-chain",
    checks=[Proved(SQRT_CORR, PARAMS)],
)
def check_proof_sqrt_chain_corrected(ctx: Any) -> Any:
    """What the second display needs, proved directly.

    Statement
    ---------
    As stated.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


GF_CHAIN = chain(
    "g-minus-f-below-1",
    "2-gamma-f < (2-gamma-f)(2-gamma+f) = (2-gamma)^2 - (1-gamma)^2 - 4 beta delta = 1 - (2 gamma - 2 + 4 beta delta) < 1",
    MRLS_V,
    MRLS_H,
    [
        2 - gamma - Fp,
        (2 - gamma - Fp) * (2 - gamma + Fp),
        (2 - gamma) ** 2 - (1 - gamma) ** 2 - 4 * bd,
        1 - (2 * gamma - 2 + 4 * bd),
        1,
    ],
    ["<", "=", "=", "<"],
)


@claim(
    "ch3.mrls.proof.g-minus-f-below-1",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="Since 2 - gamma - f > 0 and 2 - gamma + f > 1: 2 - gamma - f < (2 - gamma - f)(2 - gamma + f) "
    "= (2 - gamma)^2 - (1 - gamma)^2 - 4 beta delta = 1 - (2 gamma - 2 + 4 beta delta) < 1, with "
    "f = sqrt((1 - gamma)^2 + 4 beta delta).",
    uses=("ch3.mrls.proof.root-below-g", "ch3.mrls.proof.sqrt-chain"),
    checks=[Proved(s, PARAMS) for s in GF_CHAIN],
)
def check_proof_g_minus_f_below_1(ctx: Any) -> Any:
    """Third display of the proof that alpha_bar in (0, 1).

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


DEN_POS = [
    Statement(
        "denominator-positive", "denominator of (3.13) > 0", MRLS_V, MRLS_H, rel(1 - (2 - gamma - f_) ** 2, ">", 0)
    ),
    Statement("alpha-bar-positive", "alpha_bar > 0", MRLS_V, MRLS_H, rel(ALPHA_BAR, ">", 0)),
]


@claim(
    "ch3.mrls.proof.denominator-positive",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="Hence, the denominator of (3.13) is positive and therefore alpha_bar > 0.",
    uses=("ch3.mrls.proof.g-minus-f-below-1", "ch3.mrls.proof.numerator-positive"),
    checks=[Proved(s, PARAMS) for s in DEN_POS],
)
def check_proof_denominator_positive(ctx: Any) -> Any:
    """Denominator of (3.13) positive, alpha_bar > 0.

    Statement
    ---------
    As printed.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


h_ = 2 - gamma - Fp
NUM_CHAIN = chain(
    "numerator-chain",
    "2[f(2-gamma-f) + gamma - 1] = -(2-gamma-f)^2 + (2-gamma)^2 - (1-gamma)^2 - 4 beta delta + gamma - 1 = ... "
    "= 1 - (gamma-1) - 4 beta delta - (2-gamma-f)^2 < 1 - (2-gamma-f)^2",
    MRLS_V,
    MRLS_H,
    [
        2 * (Fp * h_ + gamma - 1),
        -(h_**2) + (2 - gamma) ** 2 - (1 - gamma) ** 2 - 4 * bd + gamma - 1,
        1 - 2 * (gamma - 1) + (gamma - 1) ** 2 - (gamma - 1) ** 2 - 4 * bd + gamma - 1 - h_**2,
        1 - (gamma - 1) - 4 * bd - h_**2,
        1 - h_**2,
    ],
    ["=", "=", "=", "<"],
)


@claim(
    "ch3.mrls.proof.numerator-chain",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="2[sqrt((1-gamma)^2 + 4 beta delta)(2 - gamma - sqrt(...)) + gamma - 1] = -(2 - gamma - sqrt(...))^2 "
    "+ (2 - gamma)^2 - (1 - gamma)^2 - 4 beta delta + gamma - 1 = 1 - 2(gamma - 1) + (gamma - 1)^2 - (gamma - 1)^2 "
    "- 4 beta delta + gamma - 1 - (2 - gamma - sqrt(...))^2 = 1 - (gamma - 1) - 4 beta delta - (2 - gamma - sqrt(...))^2 "
    "< 1 - (2 - gamma - sqrt(...))^2; hence alpha_bar < 1.",
    checks=[Proved(s, PARAMS) for s in NUM_CHAIN],
)
def check_proof_numerator_chain(ctx: Any) -> Any:
    """Fourth display: numerator of (3.13) below its denominator.

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.

    Notes
    -----
    The first equality drops a term gamma - 1: 2f(g - f) = -(g - f)^2 + g^2 - f^2, so the right side should end in + 2(gamma - 1).  The conclusion survives: the numerator equals 1 - 4 beta delta - (g - f)^2.
    """


NUM_CORR = chain(
    "numerator-chain-corrected",
    "2[f(2-gamma-f) + gamma - 1] = 1 - 4 beta delta - (2-gamma-f)^2 < 1 - (2-gamma-f)^2",
    MRLS_V,
    MRLS_H,
    [2 * (Fp * h_ + gamma - 1), 1 - 4 * bd - h_**2, 1 - h_**2],
    ["=", "<"],
)


@claim(
    "ch3.mrls.proof.numerator-chain.corrected",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.13)",),
    kind="proof step",
    form="inequality",
    statement="Corrected: 2[f(2 - gamma - f) + gamma - 1] = 1 - 4 beta delta - (2 - gamma - f)^2 < 1 - (2 - gamma - f)^2, "
    "f = sqrt((1 - gamma)^2 + 4 beta delta); hence alpha_bar < 1.",
    corrects="ch3.mrls.proof.numerator-chain",
    checks=[Proved(s, PARAMS) for s in NUM_CORR],
)
def check_proof_numerator_chain_corrected(ctx: Any) -> Any:
    """The numerator of (3.13), computed correctly.

    Statement
    ---------
    As stated.

    Checks
    ------
    sympy identity, z3 inequality, fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


AB_UNIT = [
    Statement("alpha-bar>0", "alpha_bar > 0", MRLS_V, MRLS_H, rel(ALPHA_BAR, ">", 0)),
    Statement("alpha-bar<1", "alpha_bar < 1", MRLS_V, MRLS_H, rel(ALPHA_BAR, "<", 1)),
]


@claim(
    "ch3.mrls.alpha-bar-in-unit",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.12)", "(3.13)"),
    kind="theorem",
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
    checks=[Proved(s, PARAMS) for s in AB_UNIT],
)
def check_alpha_bar_in_unit(ctx: Any) -> Any:
    """alpha_bar in (0, 1).

    Statement
    ---------
    As printed.

    Checks
    ------
    z3 on both inequalities; fuzz with gamma = 1 and near 3/2.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


# ---- (3.15) ------------------------------------------------------------------------------------
S320 = [
    Statement(
        "3.20",
        "|gamma - alpha - 1| < sqrt((gamma - alpha - 1)^2 + 4 beta delta)  (3.20)",
        MRLS_VA,
        MRLS_HA,
        rel(sp.Abs(gamma - alpha - 1), "<", sp.sqrt((gamma - alpha - 1) ** 2 + 4 * bd)),
    ),
    Statement(
        "sigma-alpha-positive",
        "gamma - alpha - 1 + sqrt((gamma - alpha - 1)^2 + 4 beta delta) > 0",
        MRLS_VA,
        MRLS_HA,
        rel(gamma - alpha - 1 + sp.sqrt((gamma - alpha - 1) ** 2 + 4 * bd), ">", 0),
    ),
]


@claim(
    "ch3.mrls.proof.3-20",
    **THM,
    hypotheses=H_A,
    equations=("(3.20)",),
    kind="proof step",
    form="inequality",
    statement="Since beta > 0 and delta > 0, |gamma - alpha - 1| < sqrt((gamma - alpha - 1)^2 + 4 beta delta) (3.20), "
    "and thus gamma - alpha - 1 + sqrt((gamma - alpha - 1)^2 + 4 beta delta) > 0.",
    checks=[Proved(s, PARAMS_A) for s in S320],
)
def check_proof_3_20(ctx: Any) -> Any:
    """(3.20) and sigma(alpha) > 0.

    Statement
    ---------
    As printed.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


SDEC = [
    Statement(
        "sigma-decreasing",
        "gamma-alpha-1+sqrt((gamma-alpha-1)^2+4bd) < gamma-1+sqrt((gamma-1)^2+4bd)",
        MRLS_VA,
        MRLS_HA,
        rel(gamma - alpha - 1 + sp.sqrt((gamma - alpha - 1) ** 2 + 4 * bd), "<", gamma - 1 + f_),
    ),
    Statement("sigma(alpha)<sigma(0)", "sigma(alpha) < sigma(0)", MRLS_VA, MRLS_HA, rel(SIGMA_A, "<", SIGMA_0)),
]


@claim(
    "ch3.mrls.proof.sigma-decreasing",
    **THM,
    hypotheses=H_A,
    equations=("(3.14)",),
    kind="proof step",
    form="inequality",
    statement="Since alpha > 0, gamma - alpha - 1 + sqrt((gamma - alpha - 1)^2 + 4 beta delta) < gamma - 1 "
    "+ sqrt((gamma - 1)^2 + 4 beta delta), hence sigma(alpha) < sigma(0).",
    checks=[Proved(s, PARAMS_A) for s in SDEC],
)
def check_proof_sigma_decreasing(ctx: Any) -> Any:
    """sigma(alpha) < sigma(0).

    Statement
    ---------
    As printed.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


POSNUM = [
    Statement("b>0", "b = gamma - 1 > 0", MRLS_V, MRLS_H, rel(b_, ">", 0)),
    Statement("c>0", "c = 4 beta delta > 0", MRLS_V, MRLS_H, rel(c_, ">", 0)),
    Statement("f>0", "f = sqrt((gamma-1)^2 + 4 beta delta) > 0", MRLS_V, MRLS_H, rel(f_, ">", 0)),
    Statement("g>0", "g = 2 - gamma > 0", MRLS_V, MRLS_H, rel(g_, ">", 0)),
]


@claim(
    "ch3.mrls.proof.positive-numbers",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.21)", "(3.22)", "(3.23)"),
    kind="proof step",
    form="inequality",
    statement="Define the positive numbers b = gamma - 1, c = 4 beta delta (3.21), f = sqrt(b^2 + c) (3.22), "
    "g = 1 - b = 2 - gamma (3.23).",
    checks=[Proved(s, PARAMS) for s in POSNUM],
)
def check_proof_positive_numbers(ctx: Any) -> Any:
    """b, c, f, g are positive.

    Statement
    ---------
    As printed.

    Checks
    ------
    One statement per number.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.

    Notes
    -----
    gamma = 1 is allowed by the theorem, and then b = 0: 'positive' holds only as nonnegative.  The proof does not use b > 0.
    """


@claim(
    "ch3.mrls.proof.positive-numbers.corrected",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.21)", "(3.22)", "(3.23)"),
    kind="proof step",
    form="inequality",
    statement="Corrected: b = gamma - 1 >= 0 and c, f, g > 0.",
    corrects="ch3.mrls.proof.positive-numbers",
    checks=[
        Proved(Statement("b>=0", "b = gamma - 1 >= 0", MRLS_V, MRLS_H, rel(b_, ">=", 0)), PARAMS),
        *[Proved(s, PARAMS) for s in POSNUM[1:]],
    ],
)
def check_proof_positive_numbers_corrected(ctx: Any) -> Any:
    """b >= 0, c, f, g > 0.

    Statement
    ---------
    As stated.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


S324 = Statement(
    "3.24",
    "alpha_bar = 2[f(g - f) + b] / (1 - (g - f)^2)  (3.24)",
    MRLS_V,
    MRLS_H,
    rel(ALPHA_BAR, "=", 2 * (f_ * (g_ - f_) + b_) / (1 - (g_ - f_) ** 2)),
)


@claim(
    "ch3.mrls.proof.3-24",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.24)",),
    kind="proof step",
    form="identity",
    statement="alpha_bar = 2[f(g - f) + b] / (1 - (g - f)^2)  (3.24).",
    checks=[Proved(S324, PARAMS)],
)
def check_proof_3_24(ctx: Any) -> Any:
    """(3.24) restates (3.13) in b, c, f, g.

    Statement
    ---------
    As printed.

    Checks
    ------
    sympy identity and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


A_CHAIN_HEAD = Statement(
    "alpha-chain.head",
    "0 < 2[f(g - f) + b] - alpha[1 - (g - f)^2]",
    MRLS_VA,
    MRLS_HA,
    rel(0, "<", 2 * (f_ * (g_ - f_) + b_) - alpha * (1 - (g_ - f_) ** 2)),
)
A_CHAIN = chain(
    "alpha-chain",
    "0 < 2 alpha[f(g-f)+b] - alpha^2[1-(g-f)^2] = ... = [alpha g + (1-alpha) f - s][alpha g + (1-alpha) f + s]",
    MRLS_VA,
    MRLS_HA,
    [
        sp.Integer(0),
        2 * alpha * (f_ * (g_ - f_) + b_) - alpha**2 * (1 - (g_ - f_) ** 2),
        alpha**2 * g_**2
        - 2 * alpha * f_**2
        + alpha**2 * f_**2
        + 2 * alpha * g_ * f_
        - 2 * alpha**2 * g_ * f_
        - alpha**2
        + 2 * b_ * alpha,
        alpha**2 * g_**2
        - 2 * alpha * f_**2
        + alpha**2 * f_**2
        + 2 * alpha * g_ * f_
        - 2 * alpha**2 * g_ * f_
        - alpha**2
        + 2 * b_ * alpha
        + f_**2
        - f_**2,
        alpha**2 * g_**2
        + (1 - alpha) ** 2 * f_**2
        + 2 * alpha * (1 - alpha) * g_ * f_
        - alpha**2
        + 2 * b_ * alpha
        - f_**2,
        (alpha * g_ + (1 - alpha) * f_) ** 2 - (alpha**2 - 2 * b_ * alpha + f_**2),
        (alpha * g_ + (1 - alpha) * f_) ** 2 - ((b_ - alpha) ** 2 + c_),
        (alpha * g_ + (1 - alpha) * f_ - s_) * (alpha * g_ + (1 - alpha) * f_ + s_),
    ],
    ["<", "=", "=", "=", "=", "=", "="],
)
A_TAIL = Statement(
    "alpha-chain.positive-factor",
    "alpha g + (1 - alpha) f + sqrt((b - alpha)^2 + c) > 0",
    MRLS_VA,
    MRLS_HA,
    rel(alpha * g_ + (1 - alpha) * f_ + s_, ">", 0),
)


@claim(
    "ch3.mrls.proof.alpha-chain",
    **THM,
    hypotheses=H_A,
    equations=("(3.24)",),
    kind="proof step",
    form="inequality",
    statement="Since alpha < alpha_bar and g - f < 1, 0 < 2[f(g - f) + b] - alpha[1 - (g - f)^2]. Hence 0 < 2 alpha "
    "[f(g - f) + b] - alpha^2 [1 - (g - f)^2] = ... = [alpha g + (1 - alpha) f - sqrt((b - alpha)^2 + c)] "
    "[alpha g + (1 - alpha) f + sqrt((b - alpha)^2 + c)]; since alpha < 1 the second factor is positive.",
    uses=("ch3.mrls.proof.g-minus-f-below-1", "ch3.mrls.proof.3-24"),
    checks=[Proved(A_CHAIN_HEAD, PARAMS_A), *[Proved(s, PARAMS_A) for s in A_CHAIN], Proved(A_TAIL, PARAMS_A)],
)
def check_proof_alpha_chain(ctx: Any) -> Any:
    """The display that turns alpha < alpha_bar into a product of two factors.

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


S_CHAIN = chain(
    "sigma-chain",
    "0 < alpha g + (1-alpha) f - s = ... = (1-alpha)[b + sqrt(b^2+c)] - [b - alpha + s]",
    MRLS_VA,
    MRLS_HA,
    [
        sp.Integer(0),
        alpha * g_ + (1 - alpha) * f_ - s_,
        alpha * (1 - b_) + (1 - alpha) * sp.sqrt(b_**2 + c_) - s_ + b_ - b_,
        (1 - alpha) * b_ + (1 - alpha) * sp.sqrt(b_**2 + c_) - (b_ - alpha + s_),
        (1 - alpha) * (b_ + sp.sqrt(b_**2 + c_)) - (b_ - alpha + s_),
    ],
    ["<", "=", "=", "="],
)
S_FINAL = chain(
    "sigma-final",
    "sigma(alpha) = (b - alpha + s)/(2 delta) < (1 - alpha)(b + sqrt(b^2 + c))/(2 delta) = (1 - alpha) sigma(0)",
    MRLS_VA,
    MRLS_HA,
    [
        SIGMA_A,
        (b_ - alpha + s_) / (2 * delta),
        (1 - alpha) * (b_ + sp.sqrt(b_**2 + c_)) / (2 * delta),
        (1 - alpha) * SIGMA_0,
    ],
    ["=", "<", "="],
)


@claim(
    "ch3.mrls.proof.sigma-chain",
    **THM,
    hypotheses=H_A,
    equations=("(3.14)", "(3.15)"),
    kind="proof step",
    form="inequality",
    statement="Therefore 0 < alpha g + (1 - alpha) f - sqrt((b - alpha)^2 + c) = ... = (1 - alpha)[b + sqrt(b^2 + c)] "
    "- [b - alpha + sqrt((b - alpha)^2 + c)]. Hence sigma(alpha) = (b - alpha + sqrt(...))/(2 delta) < (1 - alpha) "
    "(b + sqrt(b^2 + c))/(2 delta) = (1 - alpha) sigma(0).",
    uses=("ch3.mrls.proof.alpha-chain",),
    checks=[*[Proved(s, PARAMS_A) for s in S_CHAIN], *[Proved(s, PARAMS_A) for s in S_FINAL]],
)
def check_proof_sigma_chain(ctx: Any) -> Any:
    """The last two displays of the proof of (3.15).

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


S315 = chain(
    "3.15",
    "0 < sigma(alpha) < (1 - alpha) sigma(0) < sigma(0)  (3.15)",
    MRLS_VA,
    MRLS_HA,
    [sp.Integer(0), SIGMA_A, (1 - alpha) * SIGMA_0, SIGMA_0],
    ["<", "<", "<"],
)


@claim(
    "ch3.mrls.sigma-bounds",
    **THM,
    hypotheses=H_A,
    equations=("(3.14)", "(3.15)"),
    kind="theorem",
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
    checks=[Proved(s, PARAMS_A) for s in S315],
)
def check_sigma_bounds(ctx: Any) -> Any:
    """(3.15).

    Statement
    ---------
    As printed.

    Checks
    ------
    z3 on each inequality; fuzz with alpha near alpha_bar.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


# ---- (3.29)-(3.30) and the sign of a -----------------------------------------------------------
a_ = 1 - sp.sqrt((1 - gamma) ** 2 + 4 * bd)  # (3.29)
p_, g_sym = sp.symbols("p G", real=True)
S330 = Statement(
    "3.30",
    "P_k - sigma(0) I = a (P_{k-1} - sigma(0) I) - delta (P_{k-1} - sigma(0) I)^2 - alpha G_{k-1}  (3.30)",
    (gamma, beta, delta, alpha, p_, g_sym),
    MRLS_H,
    rel(
        gamma * p_ - alpha * g_sym + beta - delta * p_**2 - SIGMA_0,
        "=",
        a_ * (p_ - SIGMA_0) - delta * (p_ - SIGMA_0) ** 2 - alpha * g_sym,
    ),
)


def _p_strategy():
    from hypothesis import strategies as st

    from oracles import exact_strategies as S

    return st.tuples(mrls_params(with_alpha=True), S.interval(-10, 10), S.interval(-10, 10)).map(
        lambda t: {**t[0], "p": t[1], "G": t[2]}
    )


@claim(
    "ch3.mrls.proof.3-30",
    **THM,
    hypotheses=H_A,
    equations=("(3.18)", "(3.29)", "(3.30)", "(3.31)"),
    kind="proof step",
    form="identity",
    statement="With a = 1 - sqrt((1 - gamma)^2 + 4 beta delta) (3.29): P_k - sigma(0) I = a (P_{k-1} - sigma(0) I) "
    "- delta (P_{k-1} - sigma(0) I)^2 - alpha G_{k-1} (3.30), G_{k-1} as in (3.31).",
    reading="Both sides are polynomials in the one matrix P_{k-1} (which commutes with I) plus the same multiple of "
    "G_{k-1}; the matrix identity is therefore the scalar identity in p = P_{k-1} and G, which is what is checked.",
    checks=[Proved(S330, _p_strategy())],
)
def check_proof_3_30(ctx: Any) -> Any:
    """(3.30): the update (3.18) shifted by sigma(0).

    Statement
    ---------
    As printed.

    Checks
    ------
    sympy identity in p and G with the root as a symbol; fuzz in Arb.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


A_POS = chain(
    "a-positive",
    "(gamma-1)^2 + 4 beta delta = gamma^2 - 4 gamma + 1 + 2 gamma + 4 beta delta < (gamma-2)^2 < 1",
    MRLS_V,
    MRLS_H,
    [(gamma - 1) ** 2 + 4 * bd, gamma**2 - 4 * gamma + 1 + 2 * gamma + 4 * bd, (gamma - 2) ** 2, sp.Integer(1)],
    ["=", "<", "<"],
)
A_POS_C = Statement("a>0", "a = 1 - sqrt((1 - gamma)^2 + 4 beta delta) > 0", MRLS_V, MRLS_H, rel(a_, ">", 0))


@claim(
    "ch3.mrls.proof.a-positive",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.12)", "(3.29)"),
    kind="proof step",
    form="inequality",
    statement="From (3.12), (gamma - 1)^2 + 4 beta delta = gamma^2 - 4 gamma + 1 + 2 gamma + 4 beta delta < (gamma - 2)^2 "
    "< 1, and thus sqrt((gamma - 1)^2 + 4 beta delta) < 1, which implies a > 0.",
    checks=[*[Proved(s, PARAMS) for s in A_POS], Proved(A_POS_C, PARAMS)],
)
def check_proof_a_positive(ctx: Any) -> Any:
    """The sign of a (3.29).

    Statement
    ---------
    As printed.

    Checks
    ------
    Each link and the conclusion a > 0.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.

    Notes
    -----
    At gamma = 1, which the theorem allows, (gamma - 2)^2 = 1: the last link '< 1' fails (margin 0).  The conclusion holds because the first inequality is strict.
    """


@claim(
    "ch3.mrls.proof.a-positive.corrected",
    **THM,
    hypotheses=H_PRE,
    equations=("(3.12)", "(3.29)"),
    kind="proof step",
    form="inequality",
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
)
def check_proof_a_positive_corrected(ctx: Any) -> Any:
    """The sign of a with the boundary gamma = 1 included.

    Statement
    ---------
    As stated.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


# ---- the lower bound: f (3.32), concavity, the ends of the interval ------------------------------


def f_mu(m):
    """(3.32) f(mu) = (gamma - alpha) mu + beta - delta mu^2."""
    return (gamma - alpha) * m + beta - delta * m**2


F_ENDS = [
    Statement("f(sigma(0))=sigma(0)", "f(sigma(0)) = sigma(0)", MRLS_VA, MRLS_HA, rel(f_mu(SIGMA_0), "=", SIGMA_0)),
    Statement(
        "f(sigma(alpha))=(1-alpha)sigma(alpha)",
        "f(sigma(alpha)) = (1 - alpha) sigma(alpha)",
        MRLS_VA,
        MRLS_HA,
        rel(f_mu(SIGMA_A), "=", (1 - alpha) * SIGMA_A),
    ),
]


@claim(
    "ch3.mrls.proof.f-endpoints",
    **THM,
    hypotheses=H_A,
    equations=("(3.32)",),
    kind="proof step",
    form="equality",
    statement="f(sigma(0)) = sigma(0) and f(sigma(alpha)) = (1 - alpha) sigma(alpha), f as in (3.32).",
    checks=[Proved(s, PARAMS_A) for s in F_ENDS],
)
def check_proof_f_endpoints(ctx: Any) -> Any:
    """The values of f (3.32) at the ends of [sigma(alpha), sigma(0)].

    Statement
    ---------
    As printed.

    Checks
    ------
    Both equalities searched for counterexamples; sympy tries to prove them.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.

    Notes
    -----
    sigma(0) is the fixed point of gamma mu + beta - delta mu^2, so f(sigma(0)) = (1 - alpha) sigma(0); sigma(alpha) is the fixed point of f itself, so f(sigma(alpha)) = sigma(alpha).  The printed values are swapped.
    """


F_ENDS_C = [
    Statement(
        "f(sigma(0))=(1-alpha)sigma(0)",
        "f(sigma(0)) = (1 - alpha) sigma(0)",
        MRLS_VA,
        MRLS_HA,
        rel(f_mu(SIGMA_0), "=", (1 - alpha) * SIGMA_0),
    ),
    Statement(
        "f(sigma(alpha))=sigma(alpha)",
        "f(sigma(alpha)) = sigma(alpha)",
        MRLS_VA,
        MRLS_HA,
        rel(f_mu(SIGMA_A), "=", SIGMA_A),
    ),
]


@claim(
    "ch3.mrls.proof.f-endpoints.corrected",
    **THM,
    hypotheses=H_A,
    equations=("(3.32)",),
    kind="proof step",
    form="equality",
    statement="Corrected: f(sigma(0)) = (1 - alpha) sigma(0) and f(sigma(alpha)) = sigma(alpha).",
    corrects="ch3.mrls.proof.f-endpoints",
    checks=[Proved(s, PARAMS_A) for s in F_ENDS_C],
)
def check_proof_f_endpoints_corrected(ctx: Any) -> Any:
    """The values of f at the ends, computed.

    Statement
    ---------
    As stated.

    Checks
    ------
    sympy identities and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


F_ORDER = Statement(
    "f(sigma(0))<f(sigma(alpha))",
    "f(sigma(0)) < f(sigma(alpha))",
    MRLS_VA,
    MRLS_HA,
    rel(f_mu(SIGMA_0), "<", f_mu(SIGMA_A)),
)


@claim(
    "ch3.mrls.proof.f-order",
    **THM,
    hypotheses=H_A,
    equations=("(3.32)", "(3.15)"),
    kind="proof step",
    form="inequality",
    statement="Since f(sigma(0)) = sigma(0), f(sigma(alpha)) = (1 - alpha) sigma(alpha), and sigma(alpha) < (1 - alpha) "
    "sigma(0), it follows that f(sigma(0)) < f(sigma(alpha)) and thus sigma(alpha) is the unique minimizer of f over "
    "[sigma(alpha), sigma(0)].",
    uses=("ch3.mrls.proof.f-endpoints", "ch3.mrls.sigma-bounds"),
    checks=[Proved(F_ORDER, PARAMS_A)],
)
def check_proof_f_order(ctx: Any) -> Any:
    """Which end of the interval minimises f.

    Statement
    ---------
    As printed.

    Checks
    ------
    The inequality f(sigma(0)) < f(sigma(alpha)) searched for counterexamples.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.

    Notes
    -----
    With the correct values the order is reversed: f(sigma(alpha)) = sigma(alpha) < (1 - alpha) sigma(0) = f(sigma(0)), which is what makes sigma(alpha) the minimiser.  (With the printed values the printed inequality would not follow from (3.15) either.)
    """


F_ORDER_C = Statement(
    "f(sigma(alpha))<f(sigma(0))",
    "f(sigma(alpha)) < f(sigma(0))",
    MRLS_VA,
    MRLS_HA,
    rel(f_mu(SIGMA_A), "<", f_mu(SIGMA_0)),
)


@claim(
    "ch3.mrls.proof.f-order.corrected",
    **THM,
    hypotheses=H_A,
    equations=("(3.32)", "(3.15)"),
    kind="proof step",
    form="inequality",
    statement="Corrected: f(sigma(alpha)) = sigma(alpha) < (1 - alpha) sigma(0) = f(sigma(0)), so sigma(alpha) is the "
    "unique minimiser of f over [sigma(alpha), sigma(0)].",
    corrects="ch3.mrls.proof.f-order",
    uses=("ch3.mrls.proof.f-endpoints.corrected", "ch3.mrls.sigma-bounds"),
    checks=[Proved(F_ORDER_C, PARAMS_A)],
)
def check_proof_f_order_corrected(ctx: Any) -> Any:
    """The minimiser of f, with the correct end values.

    Statement
    ---------
    As stated.

    Checks
    ------
    z3 and fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


def _mu_strategy():
    from hypothesis import strategies as st

    from oracles import exact_strategies as S

    return st.tuples(mrls_params(with_alpha=True), S.unit(closed=True)).map(lambda t: {**t[0], "mu_t": t[1]})


mu_t = sp.Symbol("mu_t", real=True)
MU = SIGMA_A + mu_t * (SIGMA_0 - SIGMA_A)  # a point of [sigma(alpha), sigma(0)]
H_MU = (*MRLS_HA, ("0 <= t", mu_t >= 0), ("t <= 1", mu_t <= 1))
CONCAVE = [
    Statement(
        "concave-min-at-end",
        "f(mu) >= min(f(sigma(alpha)), f(sigma(0))) on [sigma(alpha), sigma(0)]",
        (*MRLS_VA, mu_t),
        H_MU,
        rel(f_mu(MU), ">=", sp.Min(f_mu(SIGMA_A), f_mu(SIGMA_0))),
    ),
    Statement(
        "lower-bound-core",
        "f(mu) >= sigma(alpha) on [sigma(alpha), sigma(0)]",
        (*MRLS_VA, mu_t),
        H_MU,
        rel(f_mu(MU), ">=", SIGMA_A),
    ),
]


@claim(
    "ch3.mrls.proof.concavity",
    **THM,
    hypotheses=list(declared(H_MU)),
    equations=("(3.32)", "(3.35)"),
    kind="proof step",
    form="inequality",
    statement="Since f is concave, its unique stationary point is its maximizer, and thus the minimizer of f over "
    "[sigma(alpha), sigma(0)] is either sigma(alpha) or sigma(0); with the end values, min f = sigma(alpha) there.",
    uses=("ch3.mrls.proof.f-order",),
    checks=[Proved(s, _mu_strategy()) for s in CONCAVE],
)
def check_proof_concavity(ctx: Any) -> Any:
    """The concavity argument: min of f on the interval is at an end, and equals sigma(alpha).

    Statement
    ---------
    mu = sigma(alpha) + t (sigma(0) - sigma(alpha)), t in [0, 1].

    Checks
    ------
    z3 on both statements; fuzz with t = 0, 1 and near them.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls.
    """


del mu, R
