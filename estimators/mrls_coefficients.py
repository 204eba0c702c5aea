"""The coefficient procedure for MRLS of section 3.7, steps i)-vi) with (3.40)-(3.42).

Given a forgetting factor ``lam`` and covariance bounds ``x > y > 0`` (upper, lower), the
procedure computes ``gamma, alpha, delta, beta`` meant to give an MRLS filter with
``sigma(0) = x`` and ``sigma(alpha) = y``.  :func:`select_coefficients` runs it as printed and
records, for every step, what it computed and whether the step did what it says.  Nothing is
hidden: a failing step is reported, and the procedure goes on where it can so the later steps
show the consequences.

What the steps amount to (derived here, checked by the tests)
-------------------------------------------------------------
With ``b = gamma - 1``, (3.41)-(3.42) solve the two equations ``delta x^2 - b x - beta = 0`` and
``delta y^2 - (b - alpha) y - beta = 0``: ``x`` and ``y`` are roots of the quadratics whose
positive roots are ``sigma(0)`` and ``sigma(alpha)``.  They are those roots exactly when
``beta > 0`` (then each quadratic has one positive root), that is when
``alpha > alpha_0 = b (x - y) / x``.

(3.40), ``x/y < b / (b - alpha)``, is equivalent to ``alpha > alpha_0`` only for
``alpha < b = gamma - 1``; for ``alpha > gamma - 1`` its right side is negative and (3.40) is
false although ``beta > 0``.  Every ``alpha`` of the thesis's examples ((3.45), (3.46), (3.50),
(3.54): ``alpha >= 0.991`` with ``gamma = 1.001``) is of this kind.  ``condition="corrected"``
replaces (3.40) in step ii) by ``alpha > alpha_0``; the default runs (3.40) as printed.

Step v) decreases ``alpha`` while ``alpha >= alpha_bar``.  Here each decrease is
``alpha <- alpha_0 + shrink (alpha - alpha_0)``: it keeps ``beta > 0``, and as
``alpha -> alpha_0``, ``beta -> 0`` and ``alpha_bar -> 1`` (3.36) when ``gamma > 1``, while
``alpha_0 < gamma - 1 < 1/2``; so the loop ends for ``gamma in (1, 3/2)``.  It also ends for
``gamma = 1`` (``alpha_0 = 0``, ``alpha_bar -> 1``).  The report records every pass.

Every decision is exact: (3.41)-(3.42) are evaluated in rational arithmetic on the float inputs
and rounded once, the scalar hypotheses are decided on exact values (see :mod:`estimators._exact`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Literal

import numpy as np

from ._exact import exact
from .errors import InputError, ParameterRangeError
from .mrls import MRLS, alpha_bar, alpha_below_alpha_bar, feasibility, sigma

__all__ = ["select_coefficients", "CoefficientReport", "Step"]


@dataclass(frozen=True)
class Step:
    """One step of the procedure: what it computed and whether it did what it says.

    ``ok`` is ``None`` for a step that was not run (an earlier step made it impossible).
    """

    label: str
    equations: str
    ok: bool | None
    computed: dict[str, Any]
    note: str = ""

    def __str__(self) -> str:
        status = {True: "ok", False: "FAILED", None: "not run"}[self.ok]
        vals = ", ".join(f"{k}={_fmt(v)}" for k, v in self.computed.items())
        return f"{self.label:>4} {self.equations:<14} {status:<8} {vals}" + (
            f"\n{'':>28}{self.note}" if self.note else ""
        )


def _fmt(v: Any) -> str:
    return f"{v:.10g}" if isinstance(v, float) else repr(v)


@dataclass(frozen=True)
class CoefficientReport:
    """Result of :func:`select_coefficients`.

    Attributes
    ----------
    lam, x, y : float
        The requested forgetting factor and upper and lower covariance bounds.
    gamma, alpha, delta, beta, alpha_bar, eps, eta : float or None
        The coefficients (``None`` where the procedure could not compute them).
    sigma_upper, sigma_lower : float or None
        ``sigma(0)`` and ``sigma(alpha)`` (3.14) of the returned float coefficients.
    ok : bool
        Whether the procedure delivered what step v) promises: the returned coefficients satisfy
        the scalar hypotheses of the theorem of section 3.5 and ``sigma(0) = x``,
        ``sigma(alpha) = y`` hold (exactly for the exact (3.41)-(3.42), to rounding for the
        returned floats).
    steps : tuple of Step
        Steps i)-vi) for the final ``alpha``.
    iterations : tuple of dict
        Every pass of steps ii)-v) (``alpha``, (3.40), ``delta``, ``beta``, ``alpha_bar``,
        ``alpha < alpha_bar``).
    termination : str
        Why the loop of step v) stopped.
    """

    lam: float
    x: float
    y: float
    gamma: float | None
    alpha: float | None
    delta: float | None
    beta: float | None
    alpha_bar: float | None
    eps: float
    eta: float
    sigma_upper: float | None
    sigma_lower: float | None
    ok: bool
    steps: tuple[Step, ...]
    iterations: tuple[dict[str, Any], ...] = field(default_factory=tuple)
    termination: str = ""

    @property
    def failures(self) -> list[Step]:
        """The steps whose check failed."""
        return [s for s in self.steps if s.ok is False]

    def estimator(self, theta0: Any, P0: Any, **kwargs: Any) -> MRLS:
        """An :class:`~estimators.MRLS` with these coefficients (``check_feasible`` as given)."""
        if self.alpha is None or self.beta is None or self.delta is None or self.gamma is None:
            raise InputError("report", "a report with computed coefficients", "a failed procedure")
        return MRLS(
            theta0,
            P0,
            alpha=self.alpha,
            gamma=self.gamma,
            beta=self.beta,
            delta=self.delta,
            eps=self.eps,
            eta=self.eta,
            **kwargs,
        )

    def __str__(self) -> str:
        head = f"MRLS coefficients for lam={self.lam:g}, x={self.x:g}, y={self.y:g}: {'ok' if self.ok else 'FAILED'}"
        lines = [head, *map(str, self.steps), f"loop: {len(self.iterations)} pass(es), {self.termination}"]
        return "\n".join(lines)


def _condition_340(b: Fraction, a: Fraction, x: Fraction, y: Fraction) -> bool | None:
    """(3.40) ``x/y < (gamma - 1)/(gamma - alpha - 1)`` exactly; ``None`` if its right side is undefined."""
    den = b - a
    return None if den == 0 else x / y < b / den


def _pass(gamma: float, alpha: float, x: float, y: float) -> dict[str, Any]:
    """Steps ii)-v) for one alpha: (3.40), (3.41)-(3.42) exactly, (3.13), alpha < alpha_bar."""
    g, a, X, Y = (exact(v) for v in (gamma, alpha, x, y))
    b = g - 1
    den = (X - Y) * (X + Y)
    delta_q = (b * (X - Y) + a * Y) / den  # (3.41)
    beta_q = X * Y * (a * X - b * (X - Y)) / den  # (3.42)
    delta, beta = float(delta_q), float(beta_q)
    scalar_ok = beta > 0 and delta > 0
    return {
        "alpha": alpha,
        "(3.40)": _condition_340(b, a, X, Y),
        "delta": delta,
        "beta": beta,
        "delta_exact": delta_q,
        "beta_exact": beta_q,
        "alpha_bar": alpha_bar(gamma, beta, delta) if scalar_ok else float("nan"),
        "alpha < alpha_bar": alpha_below_alpha_bar(alpha, gamma, beta, delta) if scalar_ok else None,
    }


def _is_upper_root(s: Fraction, c: Fraction, delta: Fraction) -> bool:
    """Whether the root ``s`` of ``delta t^2 - c t - beta`` is the one (3.14) selects (the larger)."""
    return delta > 0 and 2 * delta * s >= c


def select_coefficients(
    lam: float,
    x: float,
    y: float,
    alpha: float | None = None,
    *,
    eps: float | None = None,
    eta: float = 1.0,
    condition: Literal["printed", "corrected"] = "printed",
    shrink: float = 0.5,
    max_iter: int = 200,
) -> CoefficientReport:
    """Run the heuristic coefficient procedure of section 3.7 and report every step.

    Steps: i) ``gamma = 1/lam``; ii) choose ``alpha in (0, 1)`` with (3.40); iii) ``delta``
    (3.41) and ``beta`` (3.42); iv) ``alpha_bar`` (3.13); v) if ``alpha < alpha_bar`` done, else
    decrease ``alpha`` and repeat ii)-v); vi) choose ``eps_k`` and ``eta_k``.

    Parameters
    ----------
    lam : float
        Desired forgetting factor in (0, 1].
    x, y : float
        Desired upper and lower covariance bounds, ``x > y > 0``.
    alpha : float, optional
        The ``alpha`` of step ii).  By default the midpoint of the admissible interval: for
        (3.40) as printed ``(alpha_0, min(gamma - 1, 1))``, for ``condition="corrected"``
        ``(alpha_0, 1)``, where ``alpha_0 = (gamma - 1)(x - y)/x`` (see the module docstring).
    eps, eta : float, keyword-only
        Step vi).  The text's choice to mimic RLS: ``eps_k = lam`` (the default) and
        ``eta_k = 1``.
    condition : {"printed", "corrected"}, keyword-only
        The condition of step ii): (3.40) as printed, or ``alpha > alpha_0`` (``beta > 0``),
        which (3.40) expresses only for ``alpha < gamma - 1``.
    shrink : float in (0, 1), keyword-only
        Step v)'s decrease ``alpha <- alpha_0 + shrink (alpha - alpha_0)``.
    max_iter : int, keyword-only
        Bound on the passes of step v).

    Returns
    -------
    CoefficientReport

    Raises
    ------
    ParameterRangeError
        ``lam`` outside (0, 1], bounds not ``x > y > 0``, ``shrink`` outside (0, 1), or ``alpha``
        not finite.

    Examples
    --------
    >>> r = select_coefficients(0.999, x=100.0, y=0.001)
    >>> r.ok, [s.label for s in r.failures]
    (True, [])
    >>> r = select_coefficients(0.999, x=100.0, y=0.001, alpha=0.99)   # alpha near 1, as the text advises
    >>> [s.equations for s in r.failures]
    ['(3.40)']
    """
    for name, v in (("lam", lam), ("x", x), ("y", y), ("shrink", shrink)):
        if not np.isfinite(v):
            raise ParameterRangeError(name, "a finite number", repr(v))
    if not 0 < lam <= 1:
        raise ParameterRangeError("lam", "a forgetting factor in (0, 1]", repr(lam))
    if not (x > y > 0):
        raise ParameterRangeError("x, y", "bounds with x > y > 0 (upper, lower)", f"x={x!r}, y={y!r}")
    if not 0 < shrink < 1:
        raise ParameterRangeError("shrink", "a number in (0, 1)", repr(shrink))
    if condition not in ("printed", "corrected"):
        raise InputError("condition", '"printed" or "corrected"', repr(condition))
    x, y, lam = float(x), float(y), float(lam)
    eps_v = lam if eps is None else float(eps)
    eta_v = float(eta)

    # i) gamma = 1/lam
    gamma = 1.0 / lam
    g = exact(gamma)
    step_i = Step(
        "i)",
        "gamma = 1/lam",
        bool(1 <= g < exact(1.5)),
        {"gamma": gamma},
        "" if 1 <= g < exact(1.5) else "gamma outside [1, 3/2) required by the theorem (lam outside (2/3, 1])",
    )
    b = g - 1
    X, Y = exact(x), exact(y)
    alpha0_q = b * (X - Y) / X
    alpha0 = float(alpha0_q)
    hi = min(b, Fraction(1)) if condition == "printed" else Fraction(1)
    satisfiable = alpha0_q < hi

    # ii) the alpha to start with
    if alpha is None:
        if not satisfiable:
            note = (
                "(3.40) holds for no alpha in (0, 1): it needs alpha < gamma - 1 = 0"
                if condition == "printed"
                else "no alpha in (0, 1) has beta > 0"
            )
            step_ii = Step("ii)", "(3.40)", False, {"alpha_0": alpha0, "satisfiable": False}, note)
            rest = [
                Step("iii)", "(3.41)-(3.42)", None, {}),
                Step("iv)", "(3.13)", None, {}),
                Step("v)", "alpha<alpha_bar", None, {}),
                Step("vi)", "eps_k, eta_k", True, {"eps": eps_v, "eta": eta_v}),
            ]
            return CoefficientReport(
                lam, x, y, gamma, None, None, None, None, eps_v, eta_v, None, None, False,
                (step_i, step_ii, *rest), (), "not started: step ii) failed",
            )  # fmt: skip
        alpha = float((alpha0_q + hi) / 2)
    if not np.isfinite(alpha):
        raise ParameterRangeError("alpha", "a finite number", repr(alpha))
    alpha = float(alpha)

    # ii)-v) with the decrease loop
    iterations: list[dict[str, Any]] = []
    termination = ""
    cur = alpha
    for _ in range(max_iter):
        it = _pass(gamma, cur, x, y)
        iterations.append({k: v for k, v in it.items() if not k.endswith("_exact")})
        if it["alpha < alpha_bar"]:
            termination = "alpha < alpha_bar reached"
            break
        if not step_i.ok:
            termination = "gamma outside [1, 3/2): no alpha satisfies the theorem's hypotheses"
            break
        if not exact(cur) > alpha0_q:
            termination = f"alpha = {cur!r} <= alpha_0 = {alpha0!r}: decreasing alpha cannot give beta > 0"
            break
        nxt = float(alpha0_q + Fraction(shrink) * (exact(cur) - alpha0_q))
        if not nxt < cur:
            termination = "alpha cannot be decreased further in floating point"
            break
        cur = nxt
    else:
        termination = f"max_iter = {max_iter} passes without alpha < alpha_bar"

    last = _pass(gamma, cur, x, y)
    a = exact(cur)
    in_unit = bool(0 < a < 1)
    c340 = last["(3.40)"]
    cond_ok = bool(c340) if condition == "printed" else bool(a > alpha0_q)
    note_ii = ""
    if condition == "printed" and not c340 and a > alpha0_q:
        note_ii = (
            f"(3.40) is false (alpha > gamma - 1 = {float(b):.6g}) but beta > 0 holds: (3.40) expresses "
            "beta > 0 only for alpha < gamma - 1"
        )
    elif not a > alpha0_q:
        note_ii = f"alpha <= alpha_0 = {alpha0:.10g}: beta <= 0"
    if not in_unit:
        note_ii = (note_ii + "; " if note_ii else "") + "alpha outside (0, 1)"
    step_ii = Step(
        "ii)",
        "(3.40)" if condition == "printed" else "alpha>alpha_0",
        in_unit and cond_ok,
        {"alpha": cur, "(3.40)": c340, "alpha_0": alpha0, "satisfiable": bool(satisfiable)},
        note_ii,
    )

    delta, beta = last["delta"], last["beta"]
    dq = last["delta_exact"]
    step_iii = Step(
        "iii)",
        "(3.41)-(3.42)",
        bool(delta > 0 and beta > 0),
        {"delta": delta, "beta": beta},
        "" if (delta > 0 and beta > 0) else "the theorem needs beta > 0 and delta > 0",
    )
    ab = last["alpha_bar"]
    below = last["alpha < alpha_bar"]
    step_iv = Step(
        "iv)",
        "(3.13)",
        below is not None,
        {"alpha_bar": ab},
        "" if below is not None else "alpha_bar undefined: beta, delta > 0 and a positive (3.13) denominator needed",
    )

    # v) the promise: sigma(0) = x and sigma(alpha) = y, and the theorem's scalar hypotheses
    s_hi = sigma(0.0, gamma, beta, delta) if delta > 0 else None
    s_lo = sigma(cur, gamma, beta, delta) if delta > 0 else None
    upper_root = _is_upper_root(X, b, dq)
    lower_root = _is_upper_root(Y, b - a, dq)
    hyps = feasibility(cur, gamma, beta, delta)
    rel = {
        "rel_err_sigma0": abs(s_hi - x) / x if s_hi is not None else None,
        "rel_err_sigma_alpha": abs(s_lo - y) / y if s_lo is not None else None,
    }
    step_v = Step(
        "v)",
        "alpha<alpha_bar",
        bool(below) and upper_root and lower_root and not hyps,
        {
            "alpha < alpha_bar": below,
            "sigma(0) = x": upper_root,
            "sigma(alpha) = y": lower_root,
            "sigma(0)": s_hi,
            "sigma(alpha)": s_lo,
            **rel,
            "passes": len(iterations),
        },
        "; ".join(hyps),
    )
    step_vi = Step("vi)", "eps_k, eta_k", bool(eps_v > 0 and eta_v > 0), {"eps": eps_v, "eta": eta_v})
    ok = bool(step_v.ok) and bool(step_vi.ok)
    return CoefficientReport(
        lam, x, y, gamma, cur, delta, beta, ab, eps_v, eta_v, s_hi, s_lo, ok,
        (step_i, step_ii, step_iii, step_iv, step_v, step_vi), tuple(iterations), termination,
    )  # fmt: skip
