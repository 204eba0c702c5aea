"""Example 2 (section 3.9): the parameter sets (3.49)-(3.50) against their theorems' hypotheses, and
the first update from the printed P_0 = 100 I.
"""

from __future__ import annotations

from typing import Any

from theorems.engine.claims import claim
from theorems.engine.sources import Given
from theorems.thesis.common.reconvergence import (
    P0_VALUE,
    R_FIRST_E,
    SETS,
    printed_hypotheses,
)


@claim(
    "ch3.ex2.params-3-49",
    chapter=3,
    section="3.9",
    label="Example 2",
    equations=("(3.49)",),
    kind="example",
    form="parameters",
    statement="EFRA parameters alpha = 0.375, gamma = 0.001, delta = 0.05, beta = 1.2525 (3.49), P_0 = 100.",
    about=("ch3.efra.bounds-i",),
)
def check_params_3_49(ctx: Any) -> Any:
    """The EFRA parameters (3.49) of Example 2 against the hypotheses of Theorem 3.1 (EFRA).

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
    yield from printed_hypotheses(ctx, "EFRA", "3.49", "Example 2")


@claim(
    "ch3.ex2.params-3-50",
    chapter=3,
    section="3.9",
    label="Example 2",
    equations=("(3.50)",),
    kind="example",
    form="parameters",
    statement="MRLS parameters alpha = 0.991, gamma = 1.001, delta = 0.00001, beta = 0.001, eta = 1, eps = 0.999 (3.50), P_0 = 100.",
    about=("ch3.mrls.covariance-bounds",),
)
def check_params_3_50(ctx: Any) -> Any:
    """The MRLS parameters (3.50) of Example 2 against the hypotheses of Theorem 3.1 (MRLS).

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
    yield from printed_hypotheses(ctx, "MRLS", "3.50", "Example 2")


@claim(
    "ch3.ex2.efra-covariance",
    chapter=3,
    section="3.9",
    label="Example 2",
    equations=("(3.10)", "(3.49)"),
    kind="example",
    form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. Consider the EFRA parameters (3.49) ... Figure 3.3 shows the "
    "parameter estimates and covariance eigenvalues for RLS, EFRA, and MRLS, along with the EFRA and MRLS covariance bounds.",
    reading="The EFRA (3.49) run of the figure starts from the one initial covariance the example prints, P_0 = 100 I, and "
    "its P_k is a covariance matrix: positive semidefinite. (3.10) is read with the outer product P phi^T phi P: as "
    "printed it does not typecheck for this example's n = 4 (ch3.efra.update-well-formed), so the claim rests on it. "
    "Decided at k = 1 on a unit v orthogonal to phi(0), where v^T P_1 v = (1 + gamma) P_0 + beta - delta P_0^2 whatever "
    "the data -- an upper bound of lambda_min(P_1).",
    uses=("ch3.efra.update-well-formed",),
    about=("ch3.ex2.params-3-49",),
    checks=[Given(R_FIRST_E, {**SETS["3.49"], "P0": P0_VALUE}, "(3.49), P_0 = 100 I, n = 4", instance=False)],
)
def check_efra_covariance(ctx: Any) -> Any:
    """The first covariance update of Example 2 from the printed P_0 = 100 I with (3.49).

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

    Notes
    -----
    v^T P_1 v = 100.1 + 1.2525 - 500 = -398.65.  (3.49) with P_0 = 100 I also breaks (3.8) (ch3.ex2.params-3-49).
    """
