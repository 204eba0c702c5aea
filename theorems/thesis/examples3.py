"""Sections 3.8-3.10, Examples 1-3: the parameter sets against their theorems' hypotheses, the
covariance bounds the text states, and what the printed P_0 = 100 does to the bounded-covariance
recursions in the first step."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp

from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import check_given
from theorems.thesis.common.bounded import EFRA_H, EFRA_V, MRLS_HA, MRLS_VA, NU, SIGMA_0, SIGMA_A, SIGMA_E, value
from theorems.thesis.common.checks import Printed, hypotheses_on, printed_relation

Q = Fraction
P0 = sp.Symbol("P0", real=True)
P0_VALUE = Q(100)  # "Let lambda = 0.999, P_0 = 100, and theta_0 = 0" (P_0 = 100 I)
MRLS_EX = (*MRLS_HA, ("(3.16) sigma(alpha) <= P_0", SIGMA_A <= P0), ("(3.16) P_0 <= sigma(0)", P0 <= SIGMA_0))
EFRA_EX = (*EFRA_H, ("(3.8) sigma <= P_0", SIGMA_E <= P0), ("(3.8) P_0 <= nu", P0 <= NU))
SETS = {
    "3.45": {"alpha": Q("0.99998"), "gamma": Q("1.001"), "delta": Q("1e-7"), "beta": Q("0.001")},
    "3.46": {"alpha": Q("0.999998"), "gamma": Q("1.001"), "delta": Q(1), "beta": Q("0.001")},
    "3.49": {"alpha": Q("0.375"), "gamma": Q("0.001"), "delta": Q("0.05"), "beta": Q("1.2525")},
    "3.50": {"alpha": Q("0.991"), "gamma": Q("1.001"), "delta": Q("0.00001"), "beta": Q("0.001")},
    "3.53": {"alpha": Q("0.375"), "gamma": Q("0.001"), "delta": Q("0.05"), "beta": Q("1.2525")},
    "3.54": {"alpha": Q("0.991"), "gamma": Q("1.001"), "delta": Q(1), "beta": Q("0.001")},
}


def _params_claim(cid: str, section: str, label: str, eq: str, algo: str, text: str) -> None:
    hyps, variables = (MRLS_EX, (*MRLS_VA, P0)) if algo == "MRLS" else (EFRA_EX, (*EFRA_V, P0))
    thm = "Theorem 3.1 (MRLS)" if algo == "MRLS" else "Theorem 3.1 (EFRA)"

    def check(ctx: Any):
        yield from hypotheses_on(ctx, hyps, variables, {**SETS[eq], "P0": P0_VALUE}, what=f"({eq}) with P_0 = 100")

    check.__doc__ = (
        f"The {algo} parameters ({eq}) of {label} against the hypotheses of {thm}.\n\nChecks\n------\n"
        "Each hypothesis decided on the printed numbers (exact rationals or Arb)."
    )
    claim(
        cid,
        chapter=3,
        section=section,
        label=label,
        equations=(f"({eq})",),
        kind="example",
        form="parameters",
        statement=text,
        uses=("ch3.mrls.covariance-bounds",) if algo == "MRLS" else ("ch3.efra.bounds-i",),
    )(check)


_params_claim(
    "ch3.ex1.params-3-45",
    "3.8",
    "Example 1",
    "3.45",
    "MRLS",
    "Let lambda = 0.999, P_0 = 100, theta_0 = 0. MRLS parameters alpha = 0.99998, gamma = 1.001, delta = 1e-7, beta = 0.001, eta = 1, eps = 0.999 (3.45).",
)
_params_claim(
    "ch3.ex1.params-3-46",
    "3.8",
    "Example 1",
    "3.46",
    "MRLS",
    "MRLS parameters alpha = 0.999998, gamma = 1.001, delta = 1, beta = 0.001, eta = 1, eps = 0.999 (3.46), P_0 = 100.",
)
_params_claim(
    "ch3.ex2.params-3-49",
    "3.9",
    "Example 2",
    "3.49",
    "EFRA",
    "EFRA parameters alpha = 0.375, gamma = 0.001, delta = 0.05, beta = 1.2525 (3.49), P_0 = 100.",
)
_params_claim(
    "ch3.ex2.params-3-50",
    "3.9",
    "Example 2",
    "3.50",
    "MRLS",
    "MRLS parameters alpha = 0.991, gamma = 1.001, delta = 0.00001, beta = 0.001, eta = 1, eps = 0.999 (3.50), P_0 = 100.",
)
_params_claim(
    "ch3.ex3.params-3-53",
    "3.10",
    "Example 3",
    "3.53",
    "EFRA",
    "EFRA parameters alpha = 0.375, gamma = 0.001, delta = 0.05, beta = 1.2525 (3.53), P_0 = 100.",
)
_params_claim(
    "ch3.ex3.params-3-54",
    "3.10",
    "Example 3",
    "3.54",
    "MRLS",
    "MRLS parameters alpha = 0.991, gamma = 1.001, delta = 1 (3.54), beta = 0.001, eta = 1, eps = 0.999 (3.55), P_0 = 100.",
)


def _sigma_fn(expr: sp.Expr):
    names = ("gamma", "beta", "delta", "alpha")

    def compute(b: Any, inp: Any) -> Any:
        return value(b, expr, {k: b.num(inp[k]) for k in names})

    return compute


def _bound_claim(
    cid: str, eq: str, what: str, expr: sp.Expr, printed: str, *, corrects: str | None = None, text: str
) -> None:
    r = printed_relation(f"{what}-printed", printed, _sigma_fn(expr), what=f"{what} for ({eq})")

    def check(ctx: Any):
        yield check_given(ctx, r, SETS[eq], what=f"({eq})")

    check.__doc__ = (
        f"{what} computed from (3.14) for ({eq}), compared at the {Printed.parse(printed).digits} significant digits "
        f"printed ({printed}).\n\nChecks\n------\nArb enclosure of (3.14) from the exact printed parameters."
    )
    claim(
        cid,
        chapter=3,
        section="3.8",
        label="Example 1",
        equations=(f"({eq})", "(3.14)"),
        kind="example",
        form="number",
        statement=text,
        corrects=corrects,
        relations=(r,),
    )(check)


_bound_claim(
    "ch3.ex1.sigma-alpha-3-45",
    "3.45",
    "sigma(alpha)",
    SIGMA_A,
    "0.001",
    text="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4: sigma(alpha) = 0.001.",
)
_bound_claim(
    "ch3.ex1.sigma0-3-45",
    "3.45",
    "sigma(0)",
    SIGMA_0,
    "1.011e4",
    text="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4: sigma(0) = 1.011 x 10^4.",
)
_bound_claim(
    "ch3.ex1.sigma0-3-45.corrected",
    "3.45",
    "sigma(0)",
    SIGMA_0,
    "1.000e4",
    corrects="ch3.ex1.sigma0-3-45",
    text="Corrected: for (3.45), sigma(0) = 1.000 x 10^4 (10000.99..., to four significant digits).",
)
_bound_claim(
    "ch3.ex1.sigma-alpha-3-46",
    "3.46",
    "sigma(alpha)",
    SIGMA_A,
    "0.001",
    text="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321: sigma(alpha) = 0.001.",
)
_bound_claim(
    "ch3.ex1.sigma0-3-46",
    "3.46",
    "sigma(0)",
    SIGMA_0,
    "0.0321",
    text="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321: sigma(0) = 0.0321.",
)


# ---- the first step from P_0 = 100 I ------------------------------------------------------------------
def _first_step(algo: str):
    def fn(b: Any, inp: Any) -> Measure:
        g, be, d, p0 = (b.num(inp[k]) for k in ("gamma", "beta", "delta", "P0"))
        # a direction orthogonal to phi(0) (n = 4 >= 2): the phi-terms of (3.10)/(3.18) vanish on it
        if algo == "MRLS":
            v = g * p0 + be - d * p0 * p0
            lo = value(b, SIGMA_A, {k: b.num(inp[k]) for k in ("gamma", "beta", "delta", "alpha")})
        else:
            v = (1 + g) * p0 + be - d * p0 * p0
            lo = value(b, SIGMA_E, {k: b.num(inp[k]) for k in ("gamma", "beta", "delta", "alpha")})
        return Measure(
            margin=v - lo, test=">=0", quantities={"v^T P_1 v (v orthogonal to phi(0), |v| = 1)": v, "lower bound": lo}
        )

    return fn


R_FIRST_M = Relation(
    "first-step-mrls",
    "P_1 >= sigma(alpha) I from P_0 = 100 I (3.18), on a direction orthogonal to phi(0)",
    _first_step("MRLS"),
)
R_FIRST_E = Relation(
    "first-step-efra",
    "P_1 >= sigma I from P_0 = 100 I (3.10), on a direction orthogonal to phi(0)",
    _first_step("EFRA"),
)


def _first_claim(cid: str, section: str, label: str, eq: str, rel_: Relation, text: str) -> None:
    def check(ctx: Any):
        yield check_given(ctx, rel_, {**SETS[eq], "P0": P0_VALUE}, what=f"({eq}), P_0 = 100 I, n = 4")

    check.__doc__ = (
        f"The first covariance update of {label} from the printed P_0 = 100 I with ({eq}).\n\nChecks\n------\n"
        "On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly "
        "gamma P_0 + beta - delta P_0^2 (MRLS) or (1 + gamma) P_0 + beta - delta P_0^2 (EFRA), whatever the data."
    )
    claim(
        cid,
        chapter=3,
        section=section,
        label=label,
        equations=(f"({eq})",),
        kind="example",
        form="behaviour",
        statement=text,
        uses=(f"ch3.{cid.split('.')[1]}.params-{eq.replace('.', '-')}",),
        relations=(rel_,),
    )(check)


_first_claim(
    "ch3.ex1.mrls-3-46-covariance",
    "3.8",
    "Example 1",
    "3.46",
    R_FIRST_M,
    "With the parameters (3.46), Figure 3.2 shows the MRLS estimates and the eigenvalues of the covariance with the MRLS covariance bounds.",
)
_first_claim(
    "ch3.ex2.efra-covariance",
    "3.9",
    "Example 2",
    "3.49",
    R_FIRST_E,
    "Figure 3.3 shows the covariance eigenvalues for RLS, EFRA and MRLS with the EFRA and MRLS covariance bounds; the choice of constraint on the covariance prevents convergence of EFRA.",
)
_first_claim(
    "ch3.ex3.efra-covariance",
    "3.10",
    "Example 3",
    "3.53",
    R_FIRST_E,
    "Since EFRA and MRLS both have bounded covariance, neither can diverge (EFRA, (3.53)).",
)
_first_claim(
    "ch3.ex3.mrls-covariance",
    "3.10",
    "Example 3",
    "3.54",
    R_FIRST_M,
    "Since EFRA and MRLS both have bounded covariance, neither can diverge. The MRLS covariance is bounded to be close to zero (MRLS, (3.54)-(3.55)).",
)


def _switch(b: Any, inp: Any) -> Measure:
    # (3.52): u(k) = nu(k) for k <= 5000 and sin(k/10) for k > 5000: the deterministic branch starts at
    k = 1
    while k <= int(inp["horizon"]) and not k > 5000:
        k += 1
    return Measure(
        margin=b.num(int(inp["caption_step"]) - (k - 1)),
        test="==0",
        quantities={
            "last step of the random input by (3.52)": b.num(k - 1),
            "step in the caption": b.num(int(inp["caption_step"])),
        },
    )


R_SWITCH = Relation(
    "loss-step",
    "the loss of persistency in Figure 3.4's caption (k = 10,000) is the step where (3.52) switches",
    _switch,
    trust="integer arithmetic on the definition (3.52)",
)


@claim(
    "ch3.ex3.loss-step",
    chapter=3,
    section="3.10",
    label="Example 3",
    equations=("(3.52)",),
    kind="example",
    form="number",
    statement="Figure 3.4: Example 3: Loss of persistency at k = 10,000.",
    relations=(R_SWITCH,),
)
def check_loss_step(ctx: Any):
    """Figure 3.4's caption against (3.52) and the text ('u suddenly loses persistency at k = 5000').

    Checks
    ------
    The switch step of the input (3.52), computed from its definition.
    """
    yield check_given(ctx, R_SWITCH, {"horizon": Fraction(20000), "caption_step": Fraction(10000)}, what="(3.52)")
