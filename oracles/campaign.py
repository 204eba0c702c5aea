"""``oracles.campaign``: fuzz any Python implementation of the estimator protocol (``oracles.check``).

>>> import oracles
>>> from estimators import CRF
>>> report = oracles.check(lambda theta0, P0, lam: CRF(theta0, P0, lam), "crf", cases=20, seed=1)
>>> report.passed
True

The candidate is a *factory* ``factory(theta0, P0, **params)`` (SGD: ``factory(theta0, **params)``)
returning an object with ``theta`` (``(n,)``), ``P`` (``(n, n)``, not for SGD) and ``update(phi,
y)`` consuming ``phi`` ``(p, n)`` and ``y`` ``(p,)`` and returning a dict of extras (or ``None``);
the parameters per algorithm are listed in :mod:`oracles.cases`.  Extras the checker uses when
present: ``"residual"`` (checked against ``y_k - phi_k theta_k``), ``"beta"`` (VRF: checked
against the schedule, or replayed into the reference and checked against the forgetting law),
``"B"`` (matrix forgetting with VDF/VRDF: replayed and checked against the rule), ``"rank_R"`` /
``"Pi"`` (Theorem 7: the candidate's rank decision, which the checker holds it to), ``"mu"``.

Each case (drawn by :func:`oracles.strategies.cases`, seeded, steered by ``hypothesis.target``
toward the largest error/tolerance ratio) runs the candidate and the certified reference on the
same float64 inputs and compares them with the tolerance predicted by :mod:`oracles.agreement`
for the candidate's working precision.  A case ends in one of these statuses:

========================  ===========================================================================
``pass``                  every state (and law/rule/residual extra) within tolerance
``fail``                  a failure (below), shrunk by hypothesis to a minimal case
``beyond-precision``      passed every state the model covers; later states are beyond the working
                          precision (or the candidate stopped there, with an error or NaN)
``out-of-range``          the exact trajectory leaves the float range of the candidate
``diverged``              the exact recursion leaves the positive-definite cone (infeasible EFRA/MRLS
                          parameters) and the candidate stopped there
``ill-posed``             a rank decision of Theorem 7 within rounding of a rank change, taken
                          differently by the candidate (either branch is a correct answer)
``refused``               the candidate refused parameters that violate (or lie within rounding of)
                          the theorem's hypotheses, with an exception
``undecidable``           the reference could not decide a comparison at its precision cap
========================  ===========================================================================

Failure kinds: ``construction`` (raised on valid input), ``refused`` (refused feasible parameters),
``exception`` (an update raised although the exact trajectory is well within range and
precision), ``non-finite``, ``shape``, ``protocol`` (a missing attribute or extra),
``mutated-input``, ``theta`` / ``P`` (beyond tolerance), ``no-update``, ``law``, ``rule``,
``residual``, ``beta`` (reported rate differs from the schedule).
"""

from __future__ import annotations

import json
import math
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import hypothesis
import numpy as np
from hypothesis import HealthCheck, Phase, Verbosity, given, settings, target

from estimators.errors import InputError

from . import agreement as A
from . import strategies as S
from .cases import ALGORITHMS, Case, case_from_json, case_to_json, exact_decimal
from .files import read_json
from .generation import reproducible_generation
from .trace import FAILURE_KINDS, FAILURE_SCHEMA, STATUSES, Outcome, Trace, evaluate, run_candidate

__all__ = [
    "check",
    "CheckReport",
    "Failure",
    "Outcome",
    "Trace",
    "run_candidate",
    "evaluate",
    "replay",
    "load_failure",
    "FAILURE_KINDS",
    "STATUSES",
]


class CaseFailure(Exception):
    """Raised inside the hypothesis search for a failing case (one subclass per failure kind, so
    hypothesis shrinks distinct kinds separately)."""

    def __init__(self, case: Case, outcome: Outcome):
        super().__init__(f"{outcome.kind}: {outcome.message}")
        self.case = case
        self.outcome = outcome


_KIND_EXC: dict[str, type[CaseFailure]] = {
    k: type(f"CaseFailure_{k.replace('-', '_')}", (CaseFailure,), {}) for k in FAILURE_KINDS
}


@dataclass
class Failure:
    """A failing case, shrunk: replay it with :func:`replay`, save it with :meth:`save`.

    Attributes
    ----------
    kind, message, step, error, tolerance
        As in :class:`Outcome`.
    case : Case
        The shrunk inputs (truncated after the failing step).
    outcome : Outcome
    shrunk : bool
    """

    kind: str
    message: str
    step: int | None
    error: float | None
    tolerance: float | None
    case: Case
    outcome: Outcome
    shrunk: bool = True
    found_by: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": FAILURE_SCHEMA,
            "failure": {
                "kind": self.kind,
                "step": self.step,
                "message": self.message,
                "error": None if self.error is None else repr(float(self.error)),
                "tolerance": None if self.tolerance is None else repr(float(self.tolerance)),
                "precision": A.precision_name(self.outcome.u),
                "found_by": self.found_by,
                "shrunk": self.shrunk,
            },
            "case": case_to_json(self.case),
        }

    def save(self, path: str | Path) -> Path:
        p = Path(path)
        p.write_text(json.dumps(self.to_json(), indent=1))
        return p

    def __str__(self) -> str:
        return f"[{self.kind}] {self.case.describe()}: {self.message}"


@dataclass
class CheckReport:
    """The result of :func:`check`.

    Attributes
    ----------
    algorithm : str
    passed : bool
        No failure was found.
    failures : list of Failure
        Distinct failures (one per kind found), each shrunk.
    cases : int
        Cases evaluated before the first failure (all of them when none).
    statuses : Counter
        How those cases ended (see :data:`STATUSES`).
    ratios : ndarray
        Per case, the largest error/tolerance over the states checked.
    labels : Counter
        Kinds the strategies drew (coverage).
    elapsed : float
    seed : int
    settings : dict
    states_checked, states_total : int
        States ``theta_k, P_k`` decided against their tolerance, and all states of the cases (the
        rest are beyond working precision, out of range, ill-posed or undecidable).
    """

    algorithm: str
    passed: bool
    failures: list[Failure]
    cases: int
    statuses: Counter
    ratios: np.ndarray
    labels: Counter
    elapsed: float
    seed: int
    settings: dict = field(default_factory=dict)
    states_checked: int = 0
    states_total: int = 0

    def ratio_quantiles(self) -> dict[str, float]:
        r = self.ratios[np.isfinite(self.ratios)]
        if not r.size:
            return {}
        q = np.quantile(r, [0.5, 0.9, 0.99])
        return {"p50": float(q[0]), "p90": float(q[1]), "p99": float(q[2]), "max": float(r.max())}

    def summary(self) -> str:
        head = f"oracles.check({self.algorithm!r}): {'PASSED' if self.passed else 'FAILED'}"
        lines = [
            head + f" -- {self.cases} cases in {self.elapsed:.1f} s (seed {self.seed})",
            "  statuses: " + ", ".join(f"{k} {v}" for k, v in sorted(self.statuses.items())),
            f"  states checked: {self.states_checked} of {self.states_total}",
        ]
        q = self.ratio_quantiles()
        if q:
            lines.append("  error/tolerance: " + ", ".join(f"{k} {v:.3g}" for k, v in q.items()))
        for f in self.failures:
            lines.append(f"  FAILURE {f}")
        return "\n".join(lines)

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": "ltf-check/1",
            "algorithm": self.algorithm,
            "passed": self.passed,
            "cases": self.cases,
            "statuses": dict(self.statuses),
            "error_over_tolerance": self.ratio_quantiles(),
            "states_checked": self.states_checked,
            "states_total": self.states_total,
            "labels": dict(self.labels),
            "elapsed": self.elapsed,
            "seed": self.seed,
            "settings": self.settings,
            "failures": [f.to_json() for f in self.failures],
        }


def _minimise(factory: Callable[..., Any], case: Case, out: Outcome, kw: dict[str, Any]) -> tuple[Case, Outcome]:
    """Cut the case after the failing step when it still fails the same way."""
    if out.step is None:
        return case, out
    K = min(case.steps, int(out.step) + 1)
    if K >= case.steps or K < 1:
        return case, out
    short = case.truncated(K)
    o2 = evaluate(factory, short, **kw)
    if o2.failed and o2.kind == out.kind:
        return short, o2
    return case, out


def _split(cases: int, weights: dict[str, int]) -> dict[str, int]:
    """``cases`` split over the kinds in proportion to their weights (largest remainders), at
    least 4 each (so the total exceeds ``cases`` only for tiny budgets)."""
    total = sum(weights.values())
    raw = {m: cases * w / total for m, w in weights.items()}
    out = {m: int(math.floor(v)) for m, v in raw.items()}
    for m in sorted(raw, key=lambda m: raw[m] - out[m], reverse=True)[: cases - sum(out.values())]:
        out[m] += 1
    return {m: max(4, v) for m, v in out.items()}


def _search(
    factory: Callable[..., Any],
    strategy: Any,
    budget: int,
    seed: int,
    kw: dict[str, Any],
    shrink: bool,
    shrink_budget: int,
    record: Callable[[Case, Outcome], None],
) -> list[CaseFailure]:
    """One seeded hypothesis search over ``strategy``; the failures found, shrunk."""
    failing: dict[str, tuple[Case, Outcome]] = {}
    state = {"after_failure": 0, "found": False}
    phases = [Phase.generate, Phase.target] + ([Phase.shrink] if shrink else [])

    @settings(
        max_examples=budget,
        database=None,
        deadline=None,
        derandomize=False,
        phases=phases,
        report_multiple_bugs=True,
        suppress_health_check=list(HealthCheck),
        print_blob=False,
        verbosity=Verbosity.quiet,
    )
    @hypothesis.seed(seed)
    @given(strategy)
    def search(case: Case) -> None:
        key = case.key
        if key in failing:
            c, o = failing[key]
            raise _KIND_EXC[o.kind](c, o)
        if state["found"]:
            state["after_failure"] += 1
            if state["after_failure"] > shrink_budget:
                return
        out = evaluate(factory, case, **kw)
        if not state["found"]:
            record(case, out)
        if out.failed:
            state["found"] = True
            failing[key] = (case, out)
            raise _KIND_EXC[out.kind](case, out)
        if out.checked and math.isfinite(out.max_ratio) and out.max_ratio > 0:
            target(math.log10(out.max_ratio), label="log10(error/tolerance)")

    found: list[CaseFailure] = []
    try:
        with reproducible_generation():
            search()
    except CaseFailure as exc:
        found.append(exc)
    except BaseExceptionGroup as eg:  # noqa: F821 - Python 3.11 builtin
        m, rest = eg.split(CaseFailure)
        if m is not None:
            found.extend(_flatten(m))
        if rest is not None:
            raise rest from None
    return found


def check(
    factory: Callable[..., Any],
    algorithm: str = "crf",
    *,
    cases: int = 100,
    seed: int = 0,
    precision: str | float | None = None,
    laws: bool = True,
    rules: bool = True,
    n: tuple[int, int] = (1, 4),
    p: tuple[int, int] = (1, 3),
    length: tuple[int, int] = (1, 120),
    long_horizon: int = 10_000,
    long_every: int = 64,
    max_cond: float = 1e12,
    scenarios: bool = True,
    shrink: bool = True,
    shrink_budget: int = 80,
    tolerance_scale: float = 1.0,
    max_prec: int = 16384,
    progress: Callable[[int, Outcome], None] | None = None,
) -> CheckReport:
    """Fuzz a candidate implementation of ``algorithm`` against the certified reference.

    Parameters
    ----------
    factory : callable
        ``factory(theta0, P0, **params) -> estimator`` (SGD: ``factory(theta0, **params)``); see
        :mod:`oracles.cases` for the parameters of each algorithm.
    algorithm : str
        ``"rls"``, ``"crf"``, ``"vrf"``, ``"efra"``, ``"mrls"``, ``"matrix"`` or ``"sgd"``.
    cases : int
        Number of generated cases (hypothesis ``max_examples``).
    seed : int
        Seed of the search: the same seed, hypothesis version and candidate give the same cases.
    precision : str or float, optional
        The candidate's working precision (``"binary32"``, a unit roundoff, ...); default: from the
        dtype of its ``theta``.
    laws, rules : bool
        Also pass forgetting-law objects (VRF, VRDF) and rule objects (VDF/VRDF, InverseLambdaMax)
        to the factory.  Set ``False`` for implementations that take only numbers and arrays.
    n, p, length, long_horizon, long_every, max_cond, scenarios
        The reach of the cases (:func:`oracles.strategies.cases`).  The budget is split over the
        kinds of case of :func:`oracles.strategies.case_modes` in proportion to their weights (at
        least 4 each), each searched and steered by ``hypothesis.target`` on its own; the search
        stops after the first kind that fails.
    shrink : bool
        Shrink failing cases (hypothesis) and cut them after the failing step.
    shrink_budget : int
        Evaluations spent shrinking after the first failure.
    tolerance_scale : float
        Multiply every predicted tolerance (1 = the model; used to show the model is not loose).
    max_prec : int
        Precision cap (bits) of the certified reference.
    progress : callable, optional
        Called as ``progress(i, outcome)`` after each generated case.

    Returns
    -------
    CheckReport
    """
    if algorithm not in ALGORITHMS:
        raise InputError("algorithm", f"one of {', '.join(ALGORITHMS)}", repr(algorithm))
    if not callable(factory):
        raise InputError("factory", "a callable factory(theta0, P0, **params)", type(factory).__name__)
    if int(cases) < 1:
        raise InputError("cases", "a positive number of cases", repr(cases))
    u = None if precision is None else (A.unit_roundoff(precision) if isinstance(precision, str) else float(precision))
    kw = {"u": u, "tolerance_scale": tolerance_scale, "max_prec": max_prec}
    modes = S.case_modes(algorithm, laws=laws, rules=rules, scenarios=scenarios)
    budgets = _split(int(cases), modes)
    t0 = time.perf_counter()
    statuses: Counter = Counter()
    labels: Counter = Counter()
    ratios: list[float] = []
    evaluated = 0
    found: list[CaseFailure] = []

    states = [0, 0]  # checked, total

    def record(case: Case, out: Outcome) -> None:
        nonlocal evaluated
        evaluated += 1
        states[0] += out.checked
        states[1] += case.steps + 1
        statuses[out.status] += 1
        labels.update(case.labels)
        if out.checked:
            ratios.append(out.max_ratio)
        if progress is not None:
            progress(evaluated, out)

    for i_mode, (mode, budget) in enumerate(budgets.items()):
        strategy = S.cases(
            algorithm,
            n=n,
            p=p,
            length=length,
            long_horizon=long_horizon,
            long_every=long_every,
            max_cond=max_cond,
            laws=laws,
            rules=rules,
            scenarios=scenarios,
            mode=mode,
        )
        found += _search(factory, strategy, int(budget), int(seed) * 1000 + i_mode, kw, shrink, shrink_budget, record)
        if found:
            break  # the first kind of case with a failure is reported (shrunk); the rest are not run
    failures = []
    seen = set()
    for exc in found:
        if exc.outcome.kind in seen:
            continue
        seen.add(exc.outcome.kind)
        c, o = (exc.case, exc.outcome)
        if shrink:
            c, o = _minimise(factory, c, o, kw)
        failures.append(
            Failure(o.kind, o.message, o.step, o.error, o.tolerance, c, o, shrink, f"oracles.check seed {seed}")
        )
    return CheckReport(
        algorithm,
        not failures,
        failures,
        evaluated,
        statuses,
        np.array(ratios),
        labels,
        time.perf_counter() - t0,
        int(seed),
        {
            "cases": cases,
            "precision": precision,
            "laws": laws,
            "rules": rules,
            "n": list(n),
            "p": list(p),
            "length": list(length),
            "long_horizon": long_horizon,
            "max_cond": max_cond,
            "tolerance_scale": tolerance_scale,
            "modes": budgets,
            "hypothesis": hypothesis.__version__,
        },
        states_checked=states[0],
        states_total=states[1],
    )


def _flatten(eg: BaseException) -> list[CaseFailure]:
    if isinstance(eg, CaseFailure):
        return [eg]
    out: list[CaseFailure] = []
    for e in getattr(eg, "exceptions", ()):
        out.extend(_flatten(e))
    return out


# -- replay ------------------------------------------------------------------------------------------
def load_failure(obj: Any) -> tuple[Case, dict[str, Any]]:
    """``(case, failure info)`` from a :class:`Failure`, its JSON object, or a path to its file."""
    if isinstance(obj, Failure):
        return obj.case, obj.to_json()["failure"]
    if isinstance(obj, str | Path):
        obj = read_json(Path(obj))
    if not isinstance(obj, dict) or obj.get("schema") != FAILURE_SCHEMA:
        raise ValueError(f"not an {FAILURE_SCHEMA} object")
    return case_from_json(obj.get("case"), "case"), dict(obj.get("failure") or {})


def replay(factory: Callable[..., Any], failure: Any, **kw: Any) -> Outcome:
    """Re-run a saved failure (a :class:`Failure`, its JSON object or file) against ``factory``.

    Returns the :class:`Outcome` (``status == "fail"`` while the bug is there)."""
    case, info = load_failure(failure)
    prec = info.get("precision")
    u = A.unit_roundoff(prec) if isinstance(prec, str) and prec in A.PRECISIONS else None
    return evaluate(factory, case, u=kw.pop("u", u), **kw)


_ = exact_decimal  # re-exported for users writing cases by hand
