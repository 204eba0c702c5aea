"""Example 3 (section 3.10): the parameter sets (3.53)-(3.55) against their theorems' hypotheses,
the step of the loss of persistency, and the first update from the printed P_0 = 100 I.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import check_given
from theorems.engine.sources import Given
from theorems.thesis.common.reconvergence import (
    P0_VALUE,
    R_FIRST_E,
    R_FIRST_M,
    SETS,
    printed_hypotheses,
)


@claim(
    "ch3.ex3.params-3-53",
    chapter=3,
    section="3.10",
    label="Example 3",
    equations=("(3.53)",),
    kind="example",
    form="parameters",
    statement="EFRA parameters alpha = 0.375, gamma = 0.001, delta = 0.05, beta = 1.2525 (3.53), P_0 = 100.",
    about=("ch3.efra.bounds-i",),
)
def check_params_3_53(ctx: Any) -> Any:
    """The EFRA parameters (3.53) of Example 3 against the hypotheses of Theorem 3.1 (EFRA).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Each hypothesis decided on the printed numbers (exact rationals or Arb).

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """
    yield from printed_hypotheses(ctx, "EFRA", "3.53", "Example 3")


@claim(
    "ch3.ex3.params-3-54",
    chapter=3,
    section="3.10",
    label="Example 3",
    equations=("(3.54)",),
    kind="example",
    form="parameters",
    statement="MRLS parameters alpha = 0.991, gamma = 1.001, delta = 1 (3.54), beta = 0.001, eta = 1, eps = 0.999 (3.55), P_0 = 100.",
    about=("ch3.mrls.covariance-bounds",),
)
def check_params_3_54(ctx: Any) -> Any:
    """The MRLS parameters (3.54) of Example 3 against the hypotheses of Theorem 3.1 (MRLS).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Each hypothesis decided on the printed numbers (exact rationals or Arb).

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """
    yield from printed_hypotheses(ctx, "MRLS", "3.54", "Example 3")


@claim(
    "ch3.ex3.efra-covariance",
    chapter=3,
    section="3.10",
    label="Example 3",
    equations=("(3.10)", "(3.53)"),
    kind="example",
    form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. Consider the EFRA parameters (3.53) ... Since EFRA and MRLS "
    "both have bounded covariance, neither can diverge.",
    reading="The EFRA (3.53) run starts from the one initial covariance the example prints, P_0 = 100 I, and 'bounded "
    "covariance' presupposes that its P_k is a covariance matrix: positive semidefinite. (3.10) is read with the outer "
    "product P phi^T phi P: as printed it does not typecheck for this example's n = 4 (ch3.efra.update-well-formed), so "
    "the claim rests on it. Decided at k = 1 on a unit v orthogonal to phi(0), where v^T P_1 v = (1 + gamma) P_0 + beta "
    "- delta P_0^2 whatever the data -- an upper bound of lambda_min(P_1).",
    uses=("ch3.efra.update-well-formed",),
    about=("ch3.ex3.params-3-53",),
    checks=[Given(R_FIRST_E, {**SETS["3.53"], "P0": P0_VALUE}, "(3.53), P_0 = 100 I, n = 4", instance=False)],
)
def check_efra_covariance(ctx: Any) -> Any:
    """The first covariance update of Example 3 from the printed P_0 = 100 I with (3.53).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    (1 + gamma) P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.

    Trust
    -----
    Exact rational arithmetic on the printed numbers.
    """


@claim(
    "ch3.ex3.mrls-covariance",
    chapter=3,
    section="3.10",
    label="Example 3",
    equations=("(3.18)", "(3.54)", "(3.55)"),
    kind="example",
    form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. ... the MRLS parameters (3.54)-(3.55) ... Since EFRA and MRLS "
    "both have bounded covariance, neither can diverge. The MRLS covariance is bounded to be close to zero.",
    reading="The MRLS (3.54)-(3.55) run starts from the one initial covariance the example prints, P_0 = 100 I, and "
    "'bounded covariance' presupposes that its P_k is a covariance matrix: positive semidefinite. Decided at k = 1 on a "
    "unit v orthogonal to phi(0) (n = 4), where v^T P_1 v = gamma P_0 + beta - delta P_0^2 whatever the data -- an upper "
    "bound of lambda_min(P_1).",
    about=("ch3.ex3.params-3-54",),
    checks=[Given(R_FIRST_M, {**SETS["3.54"], "P0": P0_VALUE}, "(3.54), P_0 = 100 I, n = 4", instance=False)],
)
def check_mrls_covariance(ctx: Any) -> Any:
    """The first covariance update of Example 3 from the printed P_0 = 100 I with (3.54).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    gamma P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.

    Trust
    -----
    Exact rational arithmetic on the printed numbers.

    Notes
    -----
    v^T P_1 v = 100.1 + 0.001 - 10^4 = -9899.9.
    """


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

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    The switch step of the input (3.52), computed from its definition.

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """
    yield check_given(ctx, R_SWITCH, {"horizon": Fraction(20000), "caption_step": Fraction(10000)}, what="(3.52)")
