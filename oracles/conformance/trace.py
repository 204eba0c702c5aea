"""A candidate's run of one case and its decision against the certified reference.

:func:`run_candidate` runs an implementation of the estimator protocol on a
:class:`~oracles.conformance.cases.Case` and records a :class:`Trace`; :func:`decide` compares a trace (from
Python, or read from a file by :mod:`oracles.conformance.conform`) with the reference under the tolerance of
:mod:`oracles.conformance.agreement` and returns an :class:`Outcome`; :func:`evaluate` does both.  The
statuses and failure kinds are listed in :mod:`oracles.conformance.campaign`, which runs whole campaigns.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from estimators import forgetting as FL
from estimators import matrix as FM
from oracles.conformance import agreement as A
from oracles.conformance.cases import Case, feasible, needs_replay, solve_reference
from oracles.conformance.formulations import formulations_for, run

_TINY = float(np.finfo(float).tiny)

__all__ = [
    "Trace",
    "Outcome",
    "Weakness",
    "run_candidate",
    "evaluate",
    "decide",
    "verdict_of",
    "STATUSES",
    "VERDICTS",
    "FAILURE_KINDS",
    "FAILURE_SCHEMA",
]


STATUSES = (
    "pass",
    "fail",
    "weakness",
    "beyond-precision",
    "out-of-range",
    "diverged",
    "ill-posed",
    "refused",
    "undecidable",
    "unsupported",
)
#: The verdict tiers (Wycheproof's valid / acceptable / invalid, and two for cases not judged).
VERDICTS = ("conforms", "conforms-with-weaknesses", "fails", "out-of-range", "unsupported")
_TIER = {"fail": "fails", "weakness": "conforms-with-weaknesses", "out-of-range": "out-of-range"}
_TIER["unsupported"] = "unsupported"


def verdict_of(status: str) -> str:
    """The tier of a case status: ``fail`` fails, ``weakness`` conforms with weaknesses,
    ``out-of-range`` and ``unsupported`` are their own tiers, every other status conforms (the
    states checked agree; later ones are beyond precision, diverged, ill-posed or undecidable)."""
    return _TIER.get(status, "conforms")


FAILURE_KINDS = (
    "construction",
    "refused",
    "exception",
    "non-finite",
    "shape",
    "protocol",
    "mutated-input",
    "theta",
    "P",
    "no-update",
    "law",
    "rule",
    "residual",
    "beta",
    "reference",
)
FAILURE_SCHEMA = "ltf-failure/1"


# -- running a candidate -----------------------------------------------------------------------------
@dataclass
class Trace:
    """What a candidate produced on one case.

    Attributes
    ----------
    theta : ndarray (K'+1, n)
        ``theta_0..theta_K'`` as float64 (exact conversion of the candidate's floats).
    P : ndarray (K'+1, n, n) or None
    extras : dict of str to list
        Per-step extras (one entry per completed update, ``None`` where absent).
    u : float
        Unit roundoff of the candidate's output dtype (or the one given).
    updates : int
        Number of updates completed (``K'``).
    error : (int, str, str) or None
        ``(step, exception type, message)`` of an exception raised by ``update`` at that step, or
        by the factory (step -1).
    problems : list of (int, str, str)
        ``(step, kind, message)``: shape, protocol, mutated-input and non-finite findings.
    dtypes : list of str
        The types of ``theta_0`` and ``P_0`` as the candidate returned them (a mixed-precision
        candidate is held to the less precise one).
    """

    theta: np.ndarray
    P: np.ndarray | None
    extras: dict[str, list]
    u: float
    updates: int
    error: tuple[int, str, str] | None = None
    exception: BaseException | None = None
    problems: list[tuple[int, str, str]] = field(default_factory=list)
    dtypes: list[str] = field(default_factory=list)

    @property
    def mixed_precision(self) -> bool:
        """Whether ``theta`` and ``P`` came in different floating-point types."""
        return len(set(self.dtypes)) > 1

    def extra_array(self, name: str) -> np.ndarray | None:
        """The extra as a float array (first axis the step), or ``None`` if any step lacks it."""
        vals = self.extras.get(name)
        if vals is None or len(vals) < self.updates or any(v is None for v in vals[: self.updates]):
            return None
        try:
            return np.array([np.asarray(v, dtype=float) for v in vals[: self.updates]])
        except (TypeError, ValueError):
            return None


def _read(obj: Any, name: str, shape: tuple[int, ...]) -> tuple[np.ndarray | None, str | None, Any]:
    try:
        v = getattr(obj, name)
    except Exception as exc:  # noqa: BLE001 - any failure of the candidate is reported
        return None, f"reading {name} raised {type(exc).__name__}: {exc}", None
    try:
        a = np.asarray(v)
    except Exception as exc:  # noqa: BLE001
        return None, f"{name} is not an array ({type(exc).__name__}: {exc})", None
    if a.shape != shape:
        return None, f"{name} has shape {a.shape}, expected {shape}", None
    dt = a.dtype
    try:
        return np.array(a, dtype=np.float64), None, dt
    except (TypeError, ValueError) as exc:
        return None, f"{name} is not real ({exc})", None


def run_candidate(factory: Callable[..., Any], case: Case, *, u: float | None = None) -> Trace:
    """Run ``factory`` on a case, recording states, extras and every problem (never raises for
    anything the candidate does)."""
    n = case.n
    has_P = case.P0 is not None
    args, kw = case.factory_call()
    empty = np.zeros((0, n))
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            est = factory(*args, **kw)
        except Exception as exc:  # noqa: BLE001
            return Trace(empty, None, {}, u or A.U64, 0, (-1, type(exc).__name__, str(exc)[:500]), exc)
        try:  # an implementation whose public API has no covariance: theta is checked alone
            has_P = has_P and getattr(est, "P", None) is not None
        except Exception:  # noqa: BLE001 - reading P raised: reported below as a protocol problem
            pass
        thetas, Ps = [], []
        dtypes: list[str] = []
        extras: dict[str, list] = {}
        problems: list[tuple[int, str, str]] = []

        def state(k: int) -> bool:
            nonlocal u
            th, msg, dt = _read(est, "theta", (n,))
            if th is None:
                problems.append((k, "shape" if "shape" in (msg or "") else "protocol", msg or ""))
                return False
            thetas.append(th)
            dts = [dt]
            if has_P:
                P, msg, dtP = _read(est, "P", (n, n))
                if P is None:
                    problems.append((k, "shape" if "shape" in (msg or "") else "protocol", msg or ""))
                    thetas.pop()
                    return False
                Ps.append(P)
                dts.append(dtP)
            if k == 0:
                dtypes.extend(str(d) for d in dts)
                if u is None:  # the working precision is that of the least precise state (mixed precision)
                    u = max(A.unit_roundoff(d) for d in dts)
            bad = not np.all(np.isfinite(thetas[-1])) or (has_P and not np.all(np.isfinite(Ps[-1])))
            if bad:
                problems.append((k, "non-finite", f"theta_{k} or P_{k} is not finite"))
                return False
            return True

        ok = state(0)
        error = None
        exc_obj = None
        done = 0
        for k in range(case.steps if ok else 0):
            phi, y = case.phis[k].copy(), case.ys[k].copy()
            try:
                ex = est.update(phi, y)
            except Exception as exc:  # noqa: BLE001
                error, exc_obj = (k, type(exc).__name__, str(exc)[:500]), exc
                break
            if not (np.array_equal(phi, case.phis[k]) and np.array_equal(y, case.ys[k])):
                problems.append((k, "mutated-input", f"update modified its phi or y argument at step {k}"))
            if ex is not None and not hasattr(ex, "items"):
                problems.append((k, "protocol", f"update returned {type(ex).__name__}, expected a dict of extras"))
                ex = None
            for key, v in (ex or {}).items():
                lst = extras.setdefault(str(key), [None] * done)
                try:
                    lst.append(np.array(v, dtype=float) if not isinstance(v, str) else None)
                except (TypeError, ValueError):
                    lst.append(None)
            for lst in extras.values():
                if len(lst) < done + 1:
                    lst.append(None)
            done += 1
            if not state(k + 1):
                break
        th = np.array(thetas) if thetas else empty
        P = np.array(Ps) if has_P and Ps else (np.zeros((0, n, n)) if has_P else None)
        m = th.shape[0]
        if P is not None and P.shape[0] != m:
            P = P[:m]
        return Trace(th, P, extras, u or A.U64, min(done, max(m - 1, 0)), error, exc_obj, problems, dtypes)


# -- evaluating one case -------------------------------------------------------------------------------
@dataclass
class Weakness:
    """A correct formulation that is numerically weaker in a regime (tier ``conforms-with-weaknesses``).

    Attributes
    ----------
    formulation, title : str
        The formulation of :mod:`oracles.conformance.formulations` the trace matches and how textbooks print it.
    regime : str
        The step and the size of the quantity that makes it lose digits there.
    digits_lost : float
        Observed: ``log10`` of the largest error over the stable tolerance.
    predicted_digits : float
        The formulation's model: ``log10`` of the largest ratio of its tolerance to the stable one.
    stable : str
        The stable formulation to use instead.
    step : int
        The state where the loss is largest.
    """

    formulation: str
    title: str
    regime: str
    digits_lost: float
    predicted_digits: float
    stable: str
    step: int = 0

    def to_json(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass
class Outcome:
    """The result of one case.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.
    kind, step, message : str, int or None, str
        For ``fail``: the failure kind (:data:`FAILURE_KINDS`), the step (the state index for
        ``theta``/``P``, the update index otherwise) and a message; for other statuses the reason.
    error, tolerance : float or None
        The error and tolerance at the failing step (``theta``/``P``/``law``/``residual``).
    max_ratio : float
        Largest error/tolerance over the states checked.
    checked : int
        Number of states checked.
    agreement : Agreement or None
    notes : list of str
    """

    status: str
    kind: str = ""
    step: int | None = None
    message: str = ""
    error: float | None = None
    tolerance: float | None = None
    max_ratio: float = 0.0
    checked: int = 0
    u: float = A.U64
    agreement: A.Agreement | None = None
    notes: list[str] = field(default_factory=list)
    elapsed: float = 0.0
    reference: str = ""
    weakness: Weakness | None = None
    stable_failure: str = ""
    cause: str = ""
    cause_detail: str = ""
    trace: Trace | None = field(default=None, repr=False, compare=False)
    ref: Any = field(default=None, repr=False, compare=False)

    @property
    def failed(self) -> bool:
        return self.status == "fail"

    @property
    def verdict(self) -> str:
        """The tier of :data:`VERDICTS` this outcome belongs to."""
        return verdict_of(self.status)


def _fail(kind: str, step: int | None, msg: str, **kw: Any) -> Outcome:
    return Outcome("fail", kind, step, msg, **kw)


def _in_range(x: np.ndarray, u: float) -> bool:
    """Whether a state is well inside the float range of the candidate's precision: below the
    square root of its largest number (a step forms products of two state-sized quantities)."""
    top = _format_max(u)
    with np.errstate(all="ignore"):
        return bool(np.all(np.isfinite(x)) and np.max(np.abs(x), initial=0.0) < math.sqrt(top) * 1e-3)


def _rank_reported(tr: Trace, k: int) -> int | None:
    for name in ("rank_R", "Pi"):
        vals = tr.extras.get(name)
        if vals is not None and k < len(vals) and vals[k] is not None:
            v = np.asarray(vals[k], dtype=float)
            if name == "rank_R" and v.size == 1:
                return int(round(float(v)))
            if name == "Pi" and v.ndim == 2:
                return int(round(float(np.trace(v))))
    return None


def evaluate(
    factory: Callable[..., Any],
    case: Case,
    *,
    u: float | None = None,
    tolerance_scale: float = 1.0,
    max_prec: int = 16384,
    weaknesses: bool = True,
) -> Outcome:
    """Run a candidate and the reference on one case and decide it (see the module docstring)."""
    t0 = time.perf_counter()
    tr = run_candidate(factory, case, u=u)
    out = decide(tr, case, tolerance_scale, max_prec, weaknesses=weaknesses)
    out.elapsed = time.perf_counter() - t0
    out.u = tr.u
    return out


def decide(tr: Trace, case: Case, scale: float = 1.0, max_prec: int = 16384, *, weaknesses: bool = True) -> Outcome:
    """Decide a candidate's trace against the certified reference (see :mod:`oracles.conformance.campaign`).

    The states are first held to the tolerance of the stable evaluation; a trace that fails there
    is held to the tolerance of each weaker textbook formulation of :mod:`oracles.conformance.formulations`
    (with ``weaknesses``), and one within such a tolerance is ``weakness`` (tier
    ``conforms-with-weaknesses``) with the formulation, its regime and the digits it lost.
    """
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        return _decide(tr, case, scale, max_prec, weaknesses)


def _scaled(pred: A.Prediction, scale: float) -> A.Prediction:
    if scale == 1.0:
        return pred
    return A.Prediction(
        pred.u,
        pred.tol_theta * scale,
        None if pred.tol_P is None else pred.tol_P * scale,
        pred.valid,
        pred.loewner,
        pred.kappa_P,
        pred.band_R,
        pred.kappa_S,
        pred.reason,
    )


def _decide(tr: Trace, case: Case, scale: float, max_prec: int, weaknesses: bool) -> Outcome:
    alg = case.algorithm
    n = case.n
    if tr.error is not None and tr.error[0] == -1:
        feas, near, bad = feasible(case)
        if alg in ("efra", "mrls") and (not feas or near):
            why = "; ".join(bad) if bad else "within rounding of a hypothesis' boundary"
            return Outcome("refused", message=f"refused ({tr.error[1]}: {tr.error[2][:120]}); {why}")
        if alg in ("efra", "mrls"):
            return _fail("refused", None, f"refused feasible parameters: {tr.error[1]}: {tr.error[2]}")
        return _fail("construction", None, f"the factory raised {tr.error[1]}: {tr.error[2]}")
    early = [pb for pb in tr.problems if pb[1] in ("shape", "protocol") and pb[0] == 0]
    if early:
        return _fail(early[0][1], 0, early[0][2])
    # the reference, replaying the candidate's rates / forgetting matrices where a law or rule decides them
    rep = needs_replay(case)
    replay = None
    K_c = tr.updates
    stopped = tr.error is not None or any(pb[1] in ("non-finite", "shape", "protocol") for pb in tr.problems)
    if rep is not None:
        arr = tr.extra_array(rep) if K_c else np.zeros((0,) if rep == "beta" else (0, n, n))
        want = (K_c,) if rep == "beta" else (K_c, n, n)
        if arr is None or arr.size != int(np.prod(want)):
            return _fail("protocol", 0, f"the candidate did not report the extra {rep!r} at every step (shape {want})")
        arr = arr.reshape(want)
        bad = ~np.isfinite(arr.reshape(K_c, -1)).all(axis=1) if K_c else np.zeros(0, dtype=bool)
        if bad.any():  # a reported rate or matrix that is not a number: judged, never replayed
            k = int(np.flatnonzero(bad)[0])
            kind = "beta" if rep == "beta" else "rule"
            return _fail(
                kind, k, f"the candidate reported a non-finite {rep!r} at step {k} (a law or rule gives a finite one)"
            )
        K_ref = K_c
        if stopped and K_c < case.steps and tr.theta.shape[0] >= K_c + 1:
            # the step the candidate could not complete: its rate / matrix from the law / rule on the
            # candidate's own trajectory, to decide whether stopping there was legitimate
            extra = _law_or_rule_value(case, tr, K_c)
            # a law / rule that is not finite on the candidate's last state decides nothing: the
            # stop is then judged against the reference's K_c steps alone
            if extra is not None and np.isfinite(extra).all():
                arr = np.concatenate([arr, extra[None]], axis=0)
                K_ref = K_c + 1
        replay = {rep: arr}
    else:
        K_ref = min(case.steps, K_c + (1 if stopped else 0))
    rcase = case.truncated(K_ref)
    rr = solve_reference(rcase, tr.u, replay=replay, max_prec=max_prec)
    if rr.status != "ok":
        if rr.status == "undecidable":
            return Outcome("undecidable", message=rr.note[:300])
        return Outcome("fail", "reference", None, f"the reference failed: {rr.note[:300]}")
    assert rr.prediction is not None and rr.exact is not None and rr.data is not None
    out = _judge(tr, case, rr, _scaled(rr.prediction, scale), scale)
    if out.failed and weaknesses and out.kind in WEAK_KINDS:
        weak = _weakest_explanation(tr, case, rr, out, scale)
        if weak is not None:
            out = weak
    out.trace, out.ref = tr, rr
    return out


#: Failure kinds a weaker formulation can explain (beyond the stable tolerance, or stopping early).
WEAK_KINDS = ("theta", "P", "non-finite", "exception")


def _weakest_explanation(tr: Trace, case: Case, rr: Any, out: Outcome, scale: float) -> Outcome | None:
    """The outcome under the formulation of :mod:`oracles.conformance.formulations` that explains the trace
    (``None`` if none does).

    A formulation qualifies when the trace meets its tolerance.  Among those, the one whose own
    binary64 run (:func:`oracles.conformance.formulations.run`) is closest to the trace is the one the
    implementation follows (a tie, e.g. for a binary32 trace that every binary64 run is close to,
    goes to a formulation that checks the failing state, then to the tightest tolerance there).
    """
    k_fail = out.step if out.step is not None else 0
    cands: list[tuple[float, bool, float, Any, Outcome, A.Prediction]] = []
    for form in formulations_for(case.algorithm):
        try:
            pf = A.predict(rr.data, rr.exact, tr.u, formulation=form.name).certified(rr.exact)
        except (np.linalg.LinAlgError, ValueError, FloatingPointError):
            continue
        pf = _scaled(pf, scale)
        o = _judge(tr, case, rr, pf, scale)
        if o.failed:
            continue
        k = min(k_fail, pf.tol_theta.shape[0] - 1)
        tight = float(pf.tol_theta[k]) / max(float(rr.prediction.tol_theta[k]) * scale, _TINY)
        cands.append((_distance_to_run(tr, case, rr, form.name, k_fail), o.checked > k_fail, tight, form, o, pf))
    if not cands:
        return None
    best_d = min(c[0] for c in cands)
    near = [c for c in cands if c[0] <= 2.0 * best_d + 1e-3]
    near.sort(key=lambda c: (not c[1], c[2], c[0]))
    _, _, tight, form, o, pf = near[0]
    ag = out.agreement
    k_bad = k_fail
    observed = math.log10(out.max_ratio) if out.max_ratio > 1 and math.isfinite(out.max_ratio) else 0.0
    if ag is not None and ag.checked:
        r = ag.ratio[: max(o.checked, k_fail + 1)]
        r = r[np.isfinite(r)]
        if r.size and float(r.max()) > 1:
            observed = math.log10(float(r.max()))
            k_bad = int(np.flatnonzero(ag.ratio == r.max())[0])
    kb = min(k_bad, pf.tol_theta.shape[0] - 1)
    tight = float(pf.tol_theta[kb]) / max(float(rr.prediction.tol_theta[kb]) * scale, _TINY)
    if pf.tol_P is not None and rr.prediction.tol_P is not None:
        tight = max(tight, float(pf.tol_P[kb]) / max(float(rr.prediction.tol_P[kb]) * scale, _TINY))
    w = Weakness(
        form.name,
        form.title,
        _regime_text(form.name, rr, k_bad),
        round(observed, 2),
        round(math.log10(max(tight, 1.0)), 2),
        form.stable,
        k_bad,
    )
    o.status = "weakness"
    o.weakness = w
    o.message = (
        f"{form.name} formulation: {observed:.1f} digits beyond the stable tolerance at state {k_bad} "
        f"(its model allows {w.predicted_digits:.1f} there); {w.regime}; stable: {form.stable}"
    )
    o.stable_failure = out.message
    return o


def _distance_to_run(tr: Trace, case: Case, rr: Any, name: str, k_fail: int) -> float:
    """Largest distance of the trace to formulation ``name``'s binary64 run, in stable tolerances,
    over states ``1..k_fail+8``."""
    data, pred = rr.data, rr.prediction
    if data.B is None or case.P0 is None or tr.P is None:
        return math.inf
    m = min(tr.theta.shape[0], tr.P.shape[0], data.steps + 1, k_fail + 9)
    if m < 2:
        return math.inf
    try:
        th, P = run(name, case.theta0, case.P0, data.phis, data.ys, data.B, data.Qinv, steps=m - 1)
    except (np.linalg.LinAlgError, ValueError):
        return math.inf
    m = min(m, th.shape[0])
    with np.errstate(all="ignore"):
        d = np.linalg.norm(tr.theta[1:m] - th[1:m], axis=-1) / np.maximum(pred.tol_theta[1:m], _TINY)
        if pred.tol_P is not None:
            dp = np.linalg.norm((tr.P[1:m] - P[1:m]).reshape(m - 1, -1), axis=-1)
            d = np.maximum(d, dp / np.maximum(pred.tol_P[1:m], _TINY))
    d = d[np.isfinite(d)]
    return float(d.max()) if d.size else math.inf


def _regime_text(name: str, rr: Any, k: int) -> str:
    """The size of the quantity that makes formulation ``name`` lose digits at state ``k``."""
    ex, data = rr.exact, rr.data
    j = max(0, min(k - 1, data.steps - 1, ex.steps - 1))
    if data.steps == 0 or ex.P is None or data.B is None:
        return "at the initial state"
    P, B, phi = ex.P[j], data.B[j], data.phis[j]
    L = B @ P @ B.T
    with np.errstate(all="ignore"):
        G = L @ phi.T
        C = np.eye(phi.shape[0]) if data.Qinv is None else data.Qinv[j]
        S = C + phi @ G
        K = G @ np.linalg.pinv(S)
        Pn = ex.P[j + 1] if j + 1 <= ex.steps else L - K @ G.T
        if name == "conventional":
            r = np.linalg.norm(L) / max(np.linalg.norm(Pn), _TINY)
            return f"step {j}: the covariance contracts by ||L_k|| / ||P_(k+1)|| = {r:.3g}"
        if name == "joseph":
            F = np.eye(P.shape[0]) - K @ phi
            return f"step {j}: ||I - K_k phi_k|| = {np.linalg.norm(F, 2):.3g}"
        return f"step {j}: kappa(P_(k+1)) = {np.linalg.cond(Pn):.3g}"


def _judge(tr: Trace, case: Case, rr: Any, pred: A.Prediction, scale: float) -> Outcome:
    """Decide a trace against a reference run under one prediction (stable or a formulation's)."""
    alg = case.algorithm
    n = case.n
    K_c = tr.updates
    ex = rr.exact
    notes: list[str] = []
    until = rr.stopped_at
    if rr.stopped_at is not None:
        notes.append(f"reference {rr.note[:200]}")
    ill_steps: list[int] = []
    if alg == "matrix" and rr.data.theorem7 is not None and pred.band_R is not None:
        t7 = rr.data.theorem7
        for k in range(min(K_c, rr.exact.steps)):
            rank = int(t7["rank"][k])
            ev = t7["abs_eig"][k]
            band = float(pred.band_R[k]) if np.isfinite(pred.band_R[k]) else math.inf
            near = rank < n or float(ev[0]) <= band
            if not near:
                continue
            mine = _rank_reported(tr, k)
            if mine is not None and mine != rank:
                until = k if until is None else min(until, k)
                notes.append(
                    f"step {k}: rank(R_k) = {rank} (reference), {mine} (candidate); smallest |eig| "
                    f"{float(ev[0]):.3g} within the rounding band {band:.3g}"
                )
                break
            if mine is None:
                ill_steps.append(k)
    probs = sorted(tr.problems, key=lambda t: t[0])
    # the candidate stopped: an exception or non-finite numbers (states from there on are not compared)
    stop_state = None
    stop_msg = ""
    if tr.error is not None:
        stop_state, stop_msg = tr.error[0] + 1, f"update at step {tr.error[0]} raised {tr.error[1]}: {tr.error[2]}"
    for k, kind, msg in probs:
        if kind == "non-finite" and (stop_state is None or k < stop_state):
            stop_state, stop_msg = k, msg
    cmp_until = until
    if stop_state is not None and stop_state >= 1:
        cmp_until = stop_state - 1 if cmp_until is None else min(cmp_until, stop_state - 1)
    # states the candidate's format cannot represent: out of range, not compared
    range_state = _first_unrepresentable(ex, tr.u, min(tr.theta.shape[0], ex.steps + 1))
    if range_state is not None:
        cmp_until = range_state - 1 if cmp_until is None else min(cmp_until, range_state - 1)
    if stop_state == 0:
        cmp_until = -1  # nothing to compare: the initial state is not finite
    ag = A.compare(tr.theta, tr.P, ex, pred, until=cmp_until)
    structural = [pb for pb in probs if pb[1] in ("shape", "protocol", "mutated-input")]
    findings: list[tuple[int, int, Outcome]] = []  # (state index, priority, outcome)
    if ag.verdict == "fail":
        k = ag.first_failure
        assert k is not None
        part = ag.failed_part
        err = float(ag.err_theta[k] if part == "theta" else ag.err_P[k])  # type: ignore[index]
        tol = float(ag.tol_theta[k] if part == "theta" else ag.tol_P[k])  # type: ignore[index]
        if ill_steps and min(ill_steps) < k:
            j = min(ill_steps)
            return Outcome(
                "ill-posed",
                step=j,
                message=f"step {j}: R_k within rounding of singular and no rank reported; {part}_{k} differs "
                f"(ratio {ag.ratio[k]:.3g}); report 'rank_R' or 'Pi' to be held to a branch",
                max_ratio=float(ag.ratio[:k].max()) if k else 0.0,
                checked=k,
                agreement=ag,
            )
        kind = part
        msg = (
            f"{part}_{k}: error {err:.3g} > tolerance {tol:.3g} (ratio {ag.ratio[k]:.3g}, LRE {_lre(ag, part, k):.1f})"
        )
        if (
            k >= 1
            and np.array_equal(tr.theta[k], tr.theta[k - 1])
            and (tr.P is None or np.array_equal(tr.P[k], tr.P[k - 1]))
        ):
            moved = float(np.linalg.norm(ex.theta[k] - ex.theta[k - 1]))
            moved_P = 0.0 if ex.P is None else float(np.linalg.norm(ex.P[k] - ex.P[k - 1]))
            if moved > float(ag.tol_theta[k]) or (ag.tol_P is not None and moved_P > float(ag.tol_P[k])):
                kind = "no-update"
                msg = (
                    f"the update at step {k - 1} left theta and P unchanged; the reference moved theta by "
                    f"{moved:.3g} and P by {moved_P:.3g}"
                )
        kS = pred.kappa_S[k - 1] if pred.kappa_S is not None and k >= 1 and k - 1 < pred.kappa_S.shape[0] else np.nan
        ctx = f"kappa(P_{k}) = {pred.kappa_P[k]:.3g}" + (f", kappa(S_{k - 1}) = {kS:.3g}" if np.isfinite(kS) else "")
        findings.append((k, 1, _fail(kind, k, msg + "; " + ctx, error=err, tolerance=tol)))
    for k, kind, msg in structural:
        findings.append((k + 1 if kind == "mutated-input" else k, 0, _fail(kind, k, msg)))
    legit_stop = ""
    if stop_state is not None:
        ks = min(stop_state, ex.steps)
        if ks >= pred.verifiable_steps:
            legit_stop = "beyond-precision"
        elif (range_state is not None and ks >= range_state) or not _in_range(ex.theta[ks], tr.u):
            legit_stop = "out-of-range"
        elif ex.P is not None and not _in_range(ex.P[ks], tr.u):
            legit_stop = "out-of-range"
        elif ex.P is not None:
            with np.errstate(all="ignore"):
                Pk = ex.P[ks]
                lmin = float(np.linalg.eigvalsh(0.5 * (Pk + Pk.T))[0]) if np.all(np.isfinite(Pk)) else -1.0
            tolP = float(pred.tol_P[ks]) if pred.tol_P is not None else 0.0
            if lmin <= tolP:
                legit_stop = "diverged"
        if not legit_stop:
            kind = "exception" if tr.error is not None and stop_state == tr.error[0] + 1 else "non-finite"
            findings.append(
                (
                    stop_state,
                    2,
                    _fail(
                        kind,
                        stop_state - 1 if kind == "exception" else stop_state,
                        stop_msg + f" although the exact state {ks} is finite, in range and within precision "
                        f"(kappa(P) = {pred.kappa_P[ks]:.3g})",
                    ),
                )
            )
    # extras: residuals, reported rates, laws, rules
    upto = min(ag.checked, K_c + 1)
    findings += _check_extras(tr, case, rr, upto, scale)
    if findings:
        findings.sort(key=lambda t: (t[0], t[1]))
        o = findings[0][2]
        o.max_ratio, o.checked, o.agreement = ag.max_ratio, ag.checked, ag
        o.notes = notes
        o.reference = f"{rr.backend}" + (f" {rr.prec} bits" if rr.prec else "")
        return o
    status = "pass"
    message = ag.summary()
    if until is not None and rr.stopped_at is not None and until == rr.stopped_at:
        status, message = "undecidable", notes[0] + f"; states 0..{until} agree"
    elif until is not None:
        status, message = "ill-posed", notes[-1]
    elif legit_stop:
        status, message = legit_stop, stop_msg + f" ({legit_stop} at state {stop_state})"
    elif range_state is not None:
        status = "out-of-range"
        message = (
            f"the exact state {range_state} is outside the range of {A.precision_name(tr.u)}; "
            f"states 0..{range_state - 1} agree"
        )
    elif ag.verdict == "beyond-precision":
        status, message = "beyond-precision", ag.reason
    return Outcome(
        status,
        message=message,
        max_ratio=ag.max_ratio,
        checked=ag.checked,
        agreement=ag,
        notes=notes,
        reference=f"{rr.backend}" + (f" {rr.prec} bits" if rr.prec else ""),
    )


def _format_max(u: float) -> float:
    return {2.0**-11: 65504.0, 2.0**-24: float(np.finfo(np.float32).max)}.get(u, float(np.finfo(float).max))


def _first_unrepresentable(ex: A.ExactTrajectory, u: float, upto: int) -> int | None:
    """First state ``k < upto`` of the reference with an entry beyond the largest number of the
    candidate's format (a correct candidate cannot hold it), or ``None``."""
    top = _format_max(u)
    with np.errstate(all="ignore"):
        big = ~np.all(np.abs(ex.theta[:upto]) <= top, axis=-1)
        if ex.P is not None:
            big |= ~np.all(np.abs(ex.P[:upto]) <= top, axis=(-2, -1))
    bad = np.flatnonzero(big)
    return int(bad[0]) if bad.size else None


def _law_or_rule_value(case: Case, tr: Trace, k: int) -> np.ndarray | None:
    """``beta_k`` (a law) or ``B_k`` (a rule) evaluated in float64 on the candidate's trajectory."""
    from oracles.conformance.agreement import _residuals_exact

    try:
        e = _residuals_exact(tr.theta[: k + 1], case.phis[: k + 1], case.ys[: k + 1])
        prm = case.params
        if case.algorithm == "vrf":
            law = prm["beta"]
            st = law.start(None)
            b = 1.0
            for i in range(k + 1):
                b, st = law(st, i, e[i])
            return np.asarray(float(b))
        rule = prm["B"]
        st = rule.start(None)
        B = None
        for i in range(k + 1):
            Pi = tr.P[i] if tr.P is not None and i < tr.P.shape[0] else None
            if Pi is None:
                return None
            B, st, _ = rule(st, i, Pi, case.phis[i], e[i])
        return None if B is None else np.asarray(B, dtype=float)
    except Exception:  # noqa: BLE001 - best effort only; without it the stop is judged on state k
        return None


def _lre(ag: A.Agreement, part: str, k: int) -> float:
    arr = ag.lre_theta if part == "theta" else ag.lre_P
    return float(arr[k]) if arr is not None else float("nan")


def _check_extras(tr: Trace, case: Case, rr: Any, upto: int, scale: float = 1.0) -> list[tuple[int, int, Outcome]]:
    """Residuals, reported rates and the law/rule checks over the updates ``0..upto-2``."""
    out: list[tuple[int, int, Outcome]] = []
    K = max(0, min(tr.updates, upto - 1))
    if K == 0:
        return out
    u = tr.u
    phis, ys = case.phis[:K], case.ys[:K]
    th = tr.theta[:K]
    res = tr.extra_array("residual")
    if res is not None and res.shape[0] >= K and res[:K].size == K * case.p:
        res = res[:K].reshape(K, case.p)
        from oracles.conformance.agreement import _gamma, _residuals_exact

        e = _residuals_exact(th, phis, ys)
        rho = np.abs(ys) + np.einsum("kpn,kn->kp", np.abs(phis), np.abs(th))
        eta = (case.n + 2) * A._eta(u)  # underflow: a tiny residual may round to zero in a short format
        tol = (float(_gamma(case.n + 2, u)) * rho + 2 * u * np.abs(e) + eta) * scale
        bad = np.flatnonzero(np.any(np.abs(res.reshape(K, -1) - e) > tol, axis=-1))
        if bad.size:
            k = int(bad[0])
            out.append(
                (
                    k + 1,
                    3,
                    _fail(
                        "residual",
                        k,
                        f"extra 'residual' at step {k} is {res.reshape(K, -1)[k]!r}, "
                        f"y_k - phi_k theta_k = {e[k]!r} (tolerance {tol[k].max():.3g})",
                        error=float(np.max(np.abs(res.reshape(K, -1)[k] - e[k]))),
                        tolerance=float(tol[k].max()),
                    ),
                )
            )
    prm = case.params
    if case.algorithm == "vrf":
        b = tr.extra_array("beta")
        beta = prm["beta"]
        if b is not None and b.size >= K and b.reshape(-1).shape[0] == b.shape[0]:
            b = b.reshape(-1)[:K]
            if isinstance(beta, FL.ForgettingLaw):
                lc = A.check_law(beta, th, phis, ys, b, u, scale)
                if not lc.ok:
                    k = lc.first_bad
                    assert k is not None
                    out.append(
                        (
                            k + 1,
                            3,
                            _fail(
                                "law",
                                k,
                                lc.summary(),
                                error=float(abs(lc.found[k] - lc.expected[k])),
                                tolerance=float(lc.tol[k]),
                            ),
                        )
                    )
            else:
                sched = np.asarray(beta, dtype=float)[:K]
                tol = 2 * u * np.abs(sched) * scale  # the float given, up to one rounding
                bad = np.flatnonzero(np.abs(b - sched) > tol)
                if bad.size:
                    k = int(bad[0])
                    out.append(
                        (k + 1, 3, _fail("beta", k, f"reported beta_{k} = {b[k]!r}, the schedule gives {sched[k]!r}"))
                    )
    if case.algorithm == "matrix" and isinstance(prm.get("B"), FM.ForgettingMatrix) and tr.P is not None:
        rule = prm["B"]
        B = tr.extra_array("B")
        if B is not None:
            beta = None
            if isinstance(rule, FM.VRDF):
                bb = tr.extra_array("beta")
                beta = None if bb is None else bb.reshape(-1)
                if isinstance(rule.beta, FL.ForgettingLaw):
                    if beta is None:
                        out.append((1, 3, _fail("protocol", 0, "VRDF with a law: the extra 'beta' is not reported")))
                        return out
                    lc = A.check_law(rule.beta, th, phis, ys, beta[:K], u, scale)
                    if not lc.ok:
                        k = lc.first_bad
                        assert k is not None
                        out.append((k + 1, 3, _fail("law", k, lc.summary())))
            rc = A.check_rule(
                rule, tr.P[:K], phis, B.reshape(-1, case.n, case.n)[:K], u, None if beta is None else beta[:K], scale
            )
            if not rc.ok:
                k = rc.first_bad
                assert k is not None
                out.append((k + 1, 3, _fail("rule", k, rc.summary())))
    return out
