"""``oracles.conformance.campaign``: fuzz any Python implementation of the estimator protocol (``oracles.check``).

>>> import oracles
>>> from estimators import CRF
>>> report = oracles.check(lambda theta0, P0, lam: CRF(theta0, P0, lam), "crf", cases=20, seed=1)
>>> report.passed
True

The candidate is a *factory* ``factory(theta0, P0, **params)`` (SGD: ``factory(theta0, **params)``)
returning an object with ``theta`` (``(n,)``), ``P`` (``(n, n)``, not for SGD) and ``update(phi,
y)`` consuming ``phi`` ``(p, n)`` and ``y`` ``(p,)`` and returning a dict of extras (or ``None``);
the parameters per algorithm are listed in :mod:`oracles.conformance.cases`.  Extras the checker uses when
present: ``"residual"`` (checked against ``y_k - phi_k theta_k``), ``"beta"`` (VRF: checked
against the schedule, or replayed into the reference and checked against the forgetting law),
``"B"`` (matrix forgetting with VDF/VRDF: replayed and checked against the rule), ``"rank_R"`` /
``"Pi"`` (Theorem 7: the candidate's rank decision, which the checker holds it to), ``"mu"``.

Each case (drawn by :func:`oracles.conformance.case_strategies.cases`, seeded, steered by ``hypothesis.target``
toward the largest error/tolerance ratio) runs the candidate and the certified reference on the
same float64 inputs and compares them with the tolerance predicted by :mod:`oracles.conformance.agreement`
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
from oracles.conformance import agreement as A
from oracles.conformance import case_strategies as S
from oracles.conformance.cases import ALGORITHMS, Case, case_from_json, case_to_json, exact_decimal
from oracles.conformance.causes import diagnose
from oracles.conformance.profiles import Profile
from oracles.conformance.trace import (
    FAILURE_KINDS,
    FAILURE_SCHEMA,
    STATUSES,
    VERDICTS,
    Outcome,
    Trace,
    evaluate,
    run_candidate,
)
from oracles.files import read_json
from oracles.generation import reproducible_generation

__all__ = [
    "check",
    "CheckReport",
    "Failure",
    "Group",
    "regime",
    "VERDICTS",
    "Outcome",
    "Trace",
    "run_candidate",
    "evaluate",
    "replay",
    "load_failure",
    "FAILURE_KINDS",
    "STATUSES",
]


@dataclass
class Failure:
    """A failing (or weak) case, shrunk: replay it with :func:`replay`, save it with :meth:`save`.

    Attributes
    ----------
    kind, message, step, error, tolerance
        As in :class:`Outcome`.
    case : Case
        The shrunk inputs (truncated after the failing step).
    outcome : Outcome
    shrunk : bool
    cause : str
        The named cause (:mod:`oracles.conformance.causes`).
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
    cause: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": FAILURE_SCHEMA,
            "failure": {
                "kind": self.kind,
                "cause": self.cause,
                "verdict": self.outcome.verdict,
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
        tmp = p.with_name(p.name + ".tmp")
        tmp.write_text(json.dumps(self.to_json(), indent=1))
        tmp.replace(p)
        return p

    def __str__(self) -> str:
        c = f" ({self.cause})" if self.cause else ""
        return f"[{self.kind}{c}] {self.case.describe()}: {self.message}"


@dataclass
class Group:
    """Cases that ended the same way: one verdict tier, one cause, one regime.

    Attributes
    ----------
    verdict : str
        ``"fails"`` or ``"conforms-with-weaknesses"``.
    cause : str
        The named cause (:mod:`oracles.conformance.causes`) or, for weaknesses, the formulation
        (:mod:`oracles.conformance.formulations`).
    regime : str
        The kind of case (:func:`regime`).
    kind : str
        The failure kind of the minimal case (``theta``, ``P``, ``non-finite``, ...).
    cases : int
        How many cases of the campaign fell in the group.
    digits_lost : float
        ``log10`` of the largest error/tolerance over the group (digits beyond the tolerance).
    max_ratio : float
        The largest error/tolerance over the group.
    divergence_step : int or None
        The earliest state, over the group, where the candidate kept no correct digit (relative
        error >= 1) or stopped with a non-finite state or an exception.
    failure : Failure
        The group's minimal case (shrunk), to replay or save.
    detail : str
        What the diagnosis found (the defect's parameters, the formulation's regime).
    """

    verdict: str
    cause: str
    regime: str
    kind: str
    cases: int
    digits_lost: float
    max_ratio: float
    divergence_step: int | None
    failure: Failure
    detail: str = ""

    @property
    def severity(self) -> tuple[float, float]:
        return (0.0 if self.divergence_step is None else 1.0, self.max_ratio)

    def to_json(self) -> dict[str, Any]:
        return {
            "verdict": self.verdict,
            "cause": self.cause,
            "regime": self.regime,
            "kind": self.kind,
            "cases": self.cases,
            "digits_lost": self.digits_lost,
            "max_ratio": _finite_or_str(self.max_ratio),
            "divergence_step": self.divergence_step,
            "detail": self.detail,
            "weakness": None if self.failure.outcome.weakness is None else self.failure.outcome.weakness.to_json(),
            "minimal_case": self.failure.to_json(),
        }

    def __str__(self) -> str:
        div = "" if self.divergence_step is None else f", diverges at state {self.divergence_step}"
        return (
            f"{self.verdict}: {self.cause} [{self.regime}] in {self.cases} case(s), {self.digits_lost:.1f} digits lost "
            f"(ratio {self.max_ratio:.3g}{div}); minimal: {self.failure.case.describe()}: {self.failure.message[:240]}"
        )


def _finite_or_str(x: float) -> Any:
    return x if math.isfinite(x) else repr(x)


@dataclass
class CheckReport:
    """The result of :func:`check`.

    Attributes
    ----------
    algorithm : str
    passed : bool
        No case fails (every case conforms, possibly with weaknesses, or is out of range).
    verdict : str
        The overall tier: ``fails`` if a case fails, else ``conforms-with-weaknesses`` if a case
        does, else ``conforms`` (``out-of-range`` / ``unsupported`` if every case is).
    groups : list of Group
        Failing and weak cases grouped by cause and regime, most severe first.
    failures : list of Failure
        The minimal case of each failing group (most severe first).
    cases : int
        Distinct cases evaluated.
    statuses, verdicts : Counter
        How those cases ended (:data:`STATUSES`) and their tiers (:data:`VERDICTS`).
    ratios : ndarray
        Per case, the largest error/tolerance over the states checked (stable tolerance; cases
        that conform with weaknesses are beyond 1).
    labels : Counter
        Kinds the strategies drew (coverage).
    elapsed : float
    seed : int
    settings : dict
    states_checked, states_total : int
    profile : Profile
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
    groups: list[Group] = field(default_factory=list)
    verdicts: Counter = field(default_factory=Counter)
    profile: Profile = field(default_factory=Profile)

    @property
    def verdict(self) -> str:
        v = self.verdicts
        if v["fails"]:
            return "fails"
        if v["conforms-with-weaknesses"]:
            return "conforms-with-weaknesses"
        if v["conforms"] or not v:
            return "conforms"
        return "out-of-range" if v["out-of-range"] else "unsupported"

    @property
    def weaknesses(self) -> list[Group]:
        return [g for g in self.groups if g.verdict == "conforms-with-weaknesses"]

    def ratio_quantiles(self) -> dict[str, float]:
        r = self.ratios[np.isfinite(self.ratios)]
        if not r.size:
            return {}
        q = np.quantile(r, [0.5, 0.9, 0.99])
        return {"p50": float(q[0]), "p90": float(q[1]), "p99": float(q[2]), "max": float(r.max())}

    def summary(self) -> str:
        head = f"oracles.check({self.algorithm!r}): {self.verdict.upper()}"
        lines = [
            head + f" -- {self.cases} cases in {self.elapsed:.1f} s (seed {self.seed})",
            "  verdicts: " + ", ".join(f"{k} {self.verdicts[k]}" for k in VERDICTS if self.verdicts[k]),
            "  statuses: " + ", ".join(f"{k} {v}" for k, v in sorted(self.statuses.items())),
            f"  states checked: {self.states_checked} of {self.states_total}",
        ]
        q = self.ratio_quantiles()
        if q:
            lines.append("  error/tolerance: " + ", ".join(f"{k} {v:.3g}" for k, v in q.items()))
        for g in self.groups:
            lines.append(f"  {'FAILURE' if g.verdict == 'fails' else 'WEAKNESS'} {g}")
        return "\n".join(lines)

    def to_json(self) -> dict[str, Any]:
        return {
            "schema": "ltf-check/2",
            "algorithm": self.algorithm,
            "verdict": self.verdict,
            "passed": self.passed,
            "cases": self.cases,
            "verdicts": dict(self.verdicts),
            "statuses": dict(self.statuses),
            "error_over_tolerance": self.ratio_quantiles(),
            "states_checked": self.states_checked,
            "states_total": self.states_total,
            "labels": dict(self.labels),
            "elapsed": self.elapsed,
            "seed": self.seed,
            "profile": self.profile.to_json(),
            "settings": self.settings,
            "groups": [g.to_json() for g in self.groups],
        }


# -- regimes and grouping ------------------------------------------------------------------------------
#: Labels that name a regime, most specific first: a case's regime is the first it carries.
REGIMES = (
    ("huge", "huge regressors (1e8)"),
    ("tiny", "tiny regressors (1e-8)"),
    ("zero", "regressors vanishing"),
    ("lam~0", "lam near 0"),
    ("beta<1", "beta_k < 1"),
    ("infeasible", "infeasible parameters"),
    ("long", "long horizon"),
    ("singular-R", "exactly singular R_k"),
    ("rank-deficient", "rank-deficient regressors"),
    ("losing-pe", "losing excitation"),
    ("p>=2", "p >= 2"),
)


def regime(case: Case) -> str:
    """The regime of a case: its most specific label of :data:`REGIMES` (a scenario's name, an
    ill-conditioned ``P_0``, or ``generic``)."""
    labs = set(case.labels)
    for lab, text in REGIMES:
        if lab in labs:
            return text
    for lab in case.labels:
        if lab.startswith("scenario:"):
            return lab
        if lab.startswith("kappa~1e") and int(lab[len("kappa~1e") :] or 0) >= 8:
            return "ill-conditioned P_0"
    return "generic"


def _divergence(out: Outcome) -> int | None:
    """The first state without a correct digit, or where the candidate stopped (non-finite, raised)."""
    ag = out.agreement
    k = None
    if ag is not None and ag.steps:
        bad = np.flatnonzero(~(ag.rel_theta[: ag.steps] < 1.0))
        if bad.size:
            k = int(bad[0])
    if out.kind in ("non-finite", "exception") and out.step is not None:
        s = out.step + (1 if out.kind == "exception" else 0)
        k = s if k is None else min(k, s)
    return k


@dataclass
class _Bucket:
    verdict: str
    cause: str
    regime: str
    detail: str
    case: Case
    outcome: Outcome
    count: int = 0
    max_ratio: float = 0.0
    divergence: int | None = None

    def add(self, case: Case, out: Outcome, detail: str) -> None:
        self.count += 1
        r = out.max_ratio if out.failed else 0.0
        if out.weakness is not None:
            r = 10.0**out.weakness.digits_lost
        if out.failed and out.error is not None and out.tolerance:
            r = max(r, out.error / out.tolerance if out.tolerance > 0 else math.inf)
        if out.kind in ("non-finite", "exception") and not r:
            r = math.inf
        self.max_ratio = max(self.max_ratio, r)
        d = _divergence(out) if out.failed else None
        if d is not None:
            self.divergence = d if self.divergence is None else min(self.divergence, d)
        if _size(case) < _size(self.case):
            self.case, self.outcome, self.detail = case, out, detail


def _size(case: Case) -> tuple[int, int, int]:
    return (case.steps, case.n, case.p)


def _key(case: Case, out: Outcome) -> tuple[str, str, str, str]:
    """``(verdict, cause, regime, detail)`` of a failing or weak outcome."""
    if out.weakness is not None:
        return out.verdict, out.weakness.formulation, regime(case), out.weakness.regime
    return out.verdict, out.cause or "unknown", regime(case), out.cause_detail


def _split(cases: int, weights: dict[str, int]) -> dict[str, int]:
    """``cases`` split over the kinds in proportion to their weights (largest remainders), at
    least 4 each (so the total exceeds ``cases`` only for tiny budgets)."""
    total = sum(weights.values())
    raw = {m: cases * w / total for m, w in weights.items()}
    out = {m: int(math.floor(v)) for m, v in raw.items()}
    for m in sorted(raw, key=lambda m: raw[m] - out[m], reverse=True)[: cases - sum(out.values())]:
        out[m] += 1
    return {m: max(4, v) for m, v in out.items()}


def _search(strategy: Any, budget: int, seed: int, visit: Callable[[Case], Outcome | None]) -> None:
    """One seeded hypothesis search over ``strategy`` that never fails (so that hypothesis's
    generation, which after a failure depends on the clock, stays a function of the seed):
    ``visit`` evaluates each case and the search is steered toward large error/tolerance."""

    @settings(
        max_examples=budget,
        database=None,
        deadline=None,
        derandomize=False,
        phases=[Phase.generate, Phase.target],
        suppress_health_check=list(HealthCheck),
        print_blob=False,
        verbosity=Verbosity.quiet,
    )
    @hypothesis.seed(seed)
    @given(strategy)
    def search(case: Case) -> None:
        out = visit(case)
        if out is not None and out.checked and out.max_ratio > 0:
            target(min(math.log10(out.max_ratio), 30.0) if math.isfinite(out.max_ratio) else 30.0, label="ratio")

    with reproducible_generation():
        search()


def _evaluate(factory: Callable[..., Any], case: Case, kw: dict[str, Any]) -> Outcome:
    """Evaluate and, for a failure, diagnose its cause."""
    out = evaluate(factory, case, **kw)
    if out.failed:
        out.cause, out.cause_detail = diagnose(out, case)
    return out


def _shrink(factory: Callable[..., Any], b: _Bucket, kw: dict[str, Any], budget: int) -> tuple[Case, Outcome, bool]:
    """A smaller case of the same verdict and cause: cut after the failing step, then start later
    (from a rounded reference state) and from ``theta_0 = 0``, keeping what still fails the same
    way.  Deterministic: at most ``budget`` evaluations."""
    case, out = b.case, b.outcome
    want = (b.verdict, b.cause)
    tries = 0
    shrunk = False

    def same(c: Case) -> Outcome | None:
        nonlocal tries
        tries += 1
        try:
            o = _evaluate(factory, c, kw)
        except (ValueError, ArithmeticError):  # a simplified case the reference refuses (P_0 not definite)
            return None
        k = _key(c, o)
        return o if (k[0], k[1]) == want else None

    step = out.step if out.weakness is None else out.weakness.step
    if step is not None and 1 <= step + 1 < case.steps and tries < budget:
        c = case.truncated(step + 1)
        o = same(c)
        if o is not None:
            case, out, shrunk = c, o, True
    # start later: theta_j, P_j of the reference (rounded to float64) as the initial state
    for frac in (0.5, 0.75, 0.9):
        if tries >= budget or case.steps < 3 or case.algorithm in ("sgd", "vrf", "matrix", "efra", "mrls"):
            break
        j = int(case.steps * frac)
        ref = out.ref.exact if out.ref is not None else None
        if ref is None or j >= ref.steps:
            continue
        th, P = ref.theta[j].copy(), ref.P[j].copy() if ref.P is not None else None
        if P is None or not np.all(np.isfinite(P)) or not np.all(np.isfinite(th)):
            continue
        P = 0.5 * (P + P.T)
        if np.linalg.eigvalsh(P)[0] <= 0:
            continue
        c = Case(case.algorithm, th, P, case.phis[j:], case.ys[j:], dict(case.params), case.labels)
        o = same(c)
        if o is not None:
            case, out, shrunk = c, o, True
    if tries < budget and np.any(case.theta0 != 0):
        c = Case(case.algorithm, np.zeros(case.n), case.P0, case.phis, case.ys, dict(case.params), case.labels)
        o = same(c)
        if o is not None:
            case, out, shrunk = c, o, True
    return case, out, shrunk


def check(
    factory: Callable[..., Any],
    algorithm: str = "crf",
    *,
    cases: int = 100,
    seed: int = 0,
    precision: str | float | None = None,
    n: Any = (1, 4),
    p: Any = (1, 3),
    P0: str = "any",
    theta0: str = "any",
    laws: bool = True,
    rules: bool = True,
    length: tuple[int, int] = (1, 120),
    long_horizon: int = 10_000,
    long_every: int = 64,
    max_cond: float = 1e12,
    scenarios: bool = True,
    shrink: bool = True,
    shrink_budget: int = 24,
    weaknesses: bool = True,
    tolerance_scale: float = 1.0,
    max_prec: int = 16384,
    progress: Callable[[int, Outcome], None] | None = None,
) -> CheckReport:
    """Fuzz a candidate implementation of ``algorithm`` against the certified reference.

    Parameters
    ----------
    factory : callable
        ``factory(theta0, P0, **params) -> estimator`` (SGD: ``factory(theta0, **params)``); see
        :mod:`oracles.conformance.cases` for the parameters of each algorithm.
    algorithm : str
        ``"rls"``, ``"crf"``, ``"vrf"``, ``"efra"``, ``"mrls"``, ``"matrix"`` or ``"sgd"``.
    cases : int
        Number of generated cases (hypothesis ``max_examples``; repeated cases count once).
    seed : int
        Seed of the search: the same seed, hypothesis version and candidate give the same cases
        and the same report (nothing depends on the clock).
    precision : str or float, optional
        The candidate's working precision (``"binary32"``, a unit roundoff, ...); default: from the
        dtype of its states (the less precise one, for a mixed-precision candidate).
    n, p : int, (int, int) or str
        The profile's numbers of parameters and outputs (``1``, ``(1, 3)``, ``"1-3"``).
    P0 : {"any", "scaled-identity", "diagonal"}
        The profile's initial covariances (:mod:`oracles.conformance.profiles`: ``"scaled-identity"`` is
        ``2^j I``, exact in both conventions ``P_0 = c I`` and ``P_0 = I / delta``).
    theta0 : {"any", "zero"}
        The profile's initial estimates.
    laws, rules : bool
        Also pass forgetting-law objects (VRF, VRDF) and rule objects (VDF/VRDF, InverseLambdaMax)
        to the factory.  Set ``False`` for implementations that take only numbers and arrays.
    length, long_horizon, long_every, max_cond, scenarios
        The reach of the cases (:func:`oracles.conformance.case_strategies.cases`).  The budget is split over the
        kinds of case of :func:`oracles.conformance.case_strategies.case_modes` in proportion to their weights (at
        least 4 each), each searched and steered by ``hypothesis.target`` on its own; every kind
        is searched, whatever fails.
    shrink : bool
        Shrink the minimal case of each group (deterministically, see :func:`_shrink`).
    shrink_budget : int
        Evaluations spent shrinking each group.
    weaknesses : bool
        Accept the weaker textbook formulations of :mod:`oracles.conformance.formulations` as
        ``conforms-with-weaknesses`` (``False``: hold every case to the stable tolerance).
    tolerance_scale : float
        Multiply every predicted tolerance (1 = the model; used to show the model is not loose).
    max_prec : int
        Precision cap (bits) of the certified reference.
    progress : callable, optional
        Called as ``progress(i, outcome)`` after each distinct case.

    Returns
    -------
    CheckReport
    """
    if algorithm not in ALGORITHMS:
        raise InputError("algorithm", f"one of {', '.join(ALGORITHMS)}", repr(algorithm))
    if not callable(factory):
        raise InputError("factory", "a callable factory(theta0, P0, **params)", type(factory).__name__)
    if isinstance(cases, bool) or not isinstance(cases, int | np.integer) or int(cases) < 1:
        raise InputError("cases", "a positive number of cases", repr(cases))
    profile = Profile.of(n=n, p=p, P0=P0, theta0=theta0)
    if isinstance(precision, str):
        if precision not in A.PRECISIONS:
            raise InputError("precision", f"one of {', '.join(A.PRECISIONS)} or a unit roundoff", repr(precision))
        u = A.unit_roundoff(precision)
    else:
        u = None if precision is None else float(precision)
    kw = {"u": u, "tolerance_scale": tolerance_scale, "max_prec": max_prec, "weaknesses": weaknesses}
    modes = S.case_modes(algorithm, laws=laws, rules=rules, scenarios=scenarios)
    budgets = _split(int(cases), modes)
    t0 = time.perf_counter()
    statuses: Counter = Counter()
    verdicts: Counter = Counter()
    labels: Counter = Counter()
    ratios: list[float] = []
    seen: dict[str, Outcome] = {}
    buckets: dict[tuple[str, str, str], _Bucket] = {}
    states = [0, 0]  # checked, total

    def visit(case: Case) -> Outcome | None:
        key = case.key
        if key in seen:
            return seen[key]
        out = _evaluate(factory, case, kw)
        seen[key] = out
        states[0] += out.checked
        states[1] += case.steps + 1
        statuses[out.status] += 1
        verdicts[out.verdict] += 1
        labels.update(case.labels)
        if out.checked:
            ratios.append(out.max_ratio)
        if out.failed or out.weakness is not None:
            v, c, r, detail = _key(case, out)
            b = buckets.get((v, c, r))
            if b is None:
                b = buckets[(v, c, r)] = _Bucket(v, c, r, detail, case, out)
            b.add(case, out, detail)
        if not any(b.outcome is out for b in buckets.values()):
            out.trace = out.ref = None  # keep the reference runs of the groups' minimal cases only
        if progress is not None:
            progress(len(seen), out)
        return out

    for i_mode, (mode, budget) in enumerate(budgets.items()):
        strategy = S.cases(
            algorithm,
            n=profile.n,
            p=profile.p,
            length=length,
            long_horizon=long_horizon,
            long_every=long_every,
            max_cond=max_cond,
            laws=laws,
            rules=rules,
            scenarios=scenarios,
            mode=mode,
            profile=profile,
        )
        _search(strategy, int(budget), int(seed) * 1000 + i_mode, visit)
    groups: list[Group] = []
    order = sorted(buckets.values(), key=lambda b: (b.verdict != "fails", b.cause, b.regime))
    for b in order:
        c, o, shrunk = b.case, b.outcome, False
        if shrink:
            c, o, shrunk = _shrink(factory, b, kw, shrink_budget)
        step = o.step if o.weakness is None else o.weakness.step
        f = Failure(
            o.kind or o.status,
            o.message,
            step,
            o.error,
            o.tolerance,
            c,
            o,
            shrunk,
            f"oracles.check seed {seed}",
            b.cause,
        )
        digits = math.log10(b.max_ratio) if b.max_ratio > 1 and math.isfinite(b.max_ratio) else 0.0
        if not math.isfinite(b.max_ratio):
            digits = -math.log10(o.u)
        groups.append(
            Group(
                b.verdict, b.cause, b.regime, f.kind, b.count, round(digits, 2), b.max_ratio, b.divergence, f, b.detail
            )
        )
    groups.sort(key=lambda g: (g.verdict != "fails", [-x for x in g.severity], g.cause, g.regime))
    failures = [g.failure for g in groups if g.verdict == "fails"]
    return CheckReport(
        algorithm,
        not failures,
        failures,
        len(seen),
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
            "length": list(length),
            "long_horizon": long_horizon,
            "max_cond": max_cond,
            "tolerance_scale": tolerance_scale,
            "weaknesses": weaknesses,
            "modes": budgets,
            "hypothesis": hypothesis.__version__,
        },
        states_checked=states[0],
        states_total=states[1],
        groups=groups,
        verdicts=verdicts,
        profile=profile,
    )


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
