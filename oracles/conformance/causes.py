"""Named causes of failures: a catalogue of what implementations get wrong, and the diagnosis.

A failing case is diagnosed by re-running the recursion with each catalogued defect (in binary64,
on the case's inputs and, for laws and rules, the forgetting the candidate reported) and asking
whether the trace matches it: its error to the defective run is within ``MATCH`` times the
stable tolerance (or ``CLOSER`` times its error to the reference, where the conditioning amplifies
both runs' roundings) and at least ``MARGIN`` times smaller than its error to the reference.  Checks on
the trace itself come first (a covariance that is not symmetric or not positive definite, a
precision lower than the one declared, a scaled covariance), then the re-runs; the best match
names the cause, and a failure that matches none is ``unknown``.

The catalogue (:data:`CAUSES`) was built from the mutants of ``tests/mutants.py`` and from what
public implementations were seen to get wrong.  ``ltf conform`` and :func:`oracles.check` report
the cause of every failure and group failures by cause and regime.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from estimators import forgetting as FL
from estimators import matrix as FM
from oracles.conformance import agreement as A
from oracles.conformance.cases import Case
from oracles.conformance.trace import _judge

__all__ = ["Cause", "CAUSES", "cause", "diagnose", "MATCH", "MARGIN", "CLOSER"]

#: A defective run matches a trace when their distance is within this many stable tolerances ...
MATCH = 10.0
#: ... and this many times smaller than the trace's distance to the reference;
MARGIN = 10.0
#: or, far from both (a defect amplified by the conditioning), this much closer to it.
CLOSER = 1e-3


@dataclass(frozen=True)
class Cause:
    """A named defect.

    Attributes
    ----------
    name : str
    description : str
        What the implementation does.
    algorithms : tuple of str
        Where it is looked for (``()``: every algorithm).
    fix : str
        What to look at in the code.
    """

    name: str
    description: str
    algorithms: tuple[str, ...] = ()
    fix: str = ""


_RIC = ("rls", "crf", "vrf", "matrix")
_FORGET = ("crf", "vrf", "matrix")

CAUSES: tuple[Cause, ...] = (
    Cause(
        "inverted-lambda",
        "the forgetting factor inverted: lam where 1/lam belongs (beta_k <-> 1/beta_k, B_k <-> B_k^-1)",
        _FORGET,
        "(3.4) divides by lam; (4.13) multiplies by beta_k",
    ),
    Cause(
        "missing-lambda",
        "the forgetting factor not applied (to the covariance, or at all)",
        _FORGET,
        "the division by lam in (3.4) / the factor beta_k of (4.13)",
    ),
    Cause("lambda-twice", "the forgetting factor applied twice", _FORGET, "one division by lam per update"),
    Cause(
        "forgetting-after-update",
        "forgetting applied after the measurement update instead of before it "
        "(P_{k+1} = B (P - P phi^T (C + phi P phi^T)^-1 phi P) B^T)",
        _FORGET,
        "(4.13) forms L_k = beta_k P_k first, (4.12) updates L_k",
    ),
    Cause(
        "rate-index-shifted",
        "the forgetting rate of the previous step used (beta_{k-1} at step k)",
        ("vrf",),
        "the index of beta_k",
    ),
    Cause("transposed-forgetting-matrix", "B_k^T P_k B_k instead of B_k P_k B_k^T", ("matrix",), "(6.15)"),
    Cause("parameter-rounded", "a parameter (lam) stored in binary32", ("crf",), "a stray float32 dtype"),
    Cause(
        "old-P-in-gain",
        "the old covariance in the gain: theta_{k+1} = theta_k + P_k phi_k^T e_k",
        _RIC,
        "(4.2) / (4.11) use P_{k+1}, i.e. the a-priori gain P_k phi^T S^-1",
    ),
    Cause(
        "gain-sign",
        "the correction subtracted: theta_{k+1} = theta_k - K_k e_k",
        _RIC + ("efra", "mrls"),
        "the sign of the correction",
    ),
    Cause(
        "stale-measurement",
        "the previous measurement (phi_{k-1}, y_{k-1}) used by update k",
        _RIC,
        "the measurement passed to the update",
    ),
    Cause(
        "shifted-measurement",
        "regressor and measurement misaligned by one step (phi_{k-1} with y_k, or phi_k with y_{k-1})",
        _RIC,
        "how phi_k and y_k are paired",
    ),
    Cause(
        "skipped-rows",
        "p >= 2 handled as p = 1: only one row of phi_k (and y_k) used",
        _RIC,
        "the loop over, or the shape of, the rows of phi_k",
    ),
    Cause(
        "diagonal-innovation-inverse",
        "S_k^-1 replaced by the inverse of its diagonal (p >= 2)",
        _RIC,
        "a full p x p solve with S_k",
    ),
    Cause(
        "skipped-update",
        "an update not applied (state left unchanged at a step)",
        (),
        "early returns / conditions that skip an update",
    ),
    Cause("repeated-update", "an update applied twice with the same measurement", (), "double calls"),
    Cause(
        "scaled-prior",
        "the recursion started from a multiple c P_0 of the given P_0 (P_0 = I/delta read "
        "as delta I, a variance scaling)",
        (),
        "the convention of the initial covariance",
    ),
    Cause(
        "scaled-covariance",
        "theta right, but the reported P_k a multiple of the reference's (a covariance "
        "scaled by an estimated variance)",
        (),
        "report the P of the recursion, unscaled",
    ),
    Cause(
        "precision-lower-than-declared",
        "the trace agrees with the reference only to a lower precision than "
        "the one declared (a stray float32, a mixed-precision state)",
        (),
        "the dtype of every intermediate",
    ),
    Cause(
        "asymmetric-P",
        "P_k not symmetric beyond rounding (a covariance update never symmetrised, whose antisymmetric part grows)",
        _RIC + ("efra", "mrls"),
        "symmetrise P, or use a symmetric update",
    ),
    Cause(
        "indefinite-P",
        "P_k not positive definite although the exact P_k is",
        _RIC + ("efra", "mrls"),
        "a stable covariance update (Joseph, square root) or symmetrisation",
    ),
    Cause(
        "missing-term",
        "a term of the update omitted (EFRA/MRLS beta I or delta P^2, Theorem 7's "
        "P_{k+1}(Pi_k - I) gamma_k, an SGD window term)",
        ("efra", "mrls", "matrix", "sgd"),
        "the printed update term by term",
    ),
    Cause("swapped-parameters", "two parameters swapped (MRLS eps_k and eta_k)", ("mrls",), "(3.17)"),
    Cause(
        "a-posteriori-residual",
        "reports the a-posteriori residual y_k - phi_k theta_{k+1} as 'residual'",
        (),
        "the residual is the a-priori y_k - phi_k theta_k",
    ),
    Cause(
        "window-divisor", "(4.29)'s E_tau divided by tau + 1 instead of the printed tau", ("vrf", "matrix"), "(4.29)"
    ),
    Cause("unknown", "a failure that matches no catalogued defect", (), "replay the minimal case"),
)

_STRUCTURAL = {
    "construction": ("construction-error", "the factory raised on valid input"),
    "refused": ("refused-feasible", "feasible parameters refused"),
    "exception": ("exception", "an update raised on a state well within range and precision"),
    "non-finite": ("non-finite", "a state became NaN or infinite while the exact one is finite and in range"),
    "shape": ("shape", "a state of the wrong shape"),
    "protocol": ("protocol", "the estimator protocol not followed (attribute, extra or return value)"),
    "mutated-input": ("mutated-input", "the update modified its phi or y argument"),
    "no-update": ("skipped-update", "an update left theta and P unchanged"),
    "reference": ("reference-failure", "the reference itself failed"),
    "precision": ("precision-lower-than-declared", "the trace declares less precision than the vectors require"),
    "law": ("forgetting-law", "the reported beta_k differs from the forgetting law"),
    "rule": ("forgetting-rule", "the reported B_k differs from the VDF/VRDF rule"),
    "beta": ("reported-rate", "the reported beta_k differs from the schedule"),
    "residual": ("residual", "the reported residual differs from y_k - phi_k theta_k"),
}
CAUSES = CAUSES + tuple(
    Cause(v[0], v[1]) for v in dict.fromkeys(_STRUCTURAL.values()) if v[0] not in {c.name for c in CAUSES}
)


def cause(name: str) -> Cause:
    """The catalogue entry called ``name``."""
    for c in CAUSES:
        if c.name == name:
            return c
    raise KeyError(f"cause: expected one of {[c.name for c in CAUSES]}, found {name!r}")


# -- diagnosis ---------------------------------------------------------------------------------------
def diagnose(out: Any, case: Case) -> tuple[str, str]:
    """``(cause, detail)`` of a failing :class:`oracles.conformance.trace.Outcome` (its ``trace`` and ``ref``
    attached by :func:`oracles.conformance.trace.decide`)."""
    kind = out.kind
    tr, rr = getattr(out, "trace", None), getattr(out, "ref", None)
    if kind == "residual" and tr is not None:
        return _residual_cause(tr, case)
    if kind == "law" and tr is not None:
        return _law_cause(tr, case)
    if kind == "rule" and tr is not None:
        return _rule_cause(tr, case)
    if kind in _STRUCTURAL and kind not in ("non-finite", "exception", "no-update"):
        return _STRUCTURAL[kind]
    if tr is None or rr is None or rr.exact is None or rr.prediction is None:
        return _STRUCTURAL.get(kind, ("unknown", out.message[:200]))
    k_fail = out.step if out.step is not None else tr.theta.shape[0] - 1
    with np.errstate(all="ignore"):
        found = _covariance_checks(tr, case, rr, k_fail)
        if found is None:
            found = _rerun_causes(tr, case, rr, out, k_fail)
        if found is None:
            found = _trace_checks(tr, case, rr, out, k_fail)
    if found is not None:
        return found
    return _STRUCTURAL.get(kind, ("unknown", out.message[:200]))


def _tols(rr: Any) -> tuple[np.ndarray, np.ndarray | None]:
    pred = rr.prediction
    return pred.tol_theta, pred.tol_P


def _covariance_checks(tr: Any, case: Case, rr: Any, k_fail: int) -> tuple[str, str] | None:
    """The covariance itself: symmetric, and positive definite where the exact one is."""
    ex = rr.exact
    tol_t, tol_p = _tols(rr)
    m = min(tr.theta.shape[0], ex.steps + 1, tol_t.shape[0])
    upto = min(m, k_fail + 1)
    if tr.P is not None and tol_p is not None:
        for k in range(upto):
            Pk = tr.P[k]
            if not np.all(np.isfinite(Pk)):
                break
            asym = float(np.linalg.norm(Pk - Pk.T))
            if asym > max(float(tol_p[k]), 0.0) and asym > 0:
                return "asymmetric-P", f"||P_{k} - P_{k}^T|| = {asym:.3g} > tolerance {float(tol_p[k]):.3g}"
            lmin = float(np.linalg.eigvalsh(0.5 * (Pk + Pk.T))[0])
            lex = float(np.linalg.eigvalsh(0.5 * (ex.P[k] + ex.P[k].T))[0]) if np.all(np.isfinite(ex.P[k])) else 0
            if lmin < -float(tol_p[k]) and lex > 0:
                return "indefinite-P", f"lambda_min(P_{k}) = {lmin:.3g} < 0 (exact {lex:.3g})"
    return None


def _trace_checks(tr: Any, case: Case, rr: Any, out: Any, k_fail: int) -> tuple[str, str] | None:
    """A lower precision than declared; theta right with a scaled covariance."""
    ex = rr.exact
    tol_t, tol_p = _tols(rr)
    # a lower precision than declared
    lower = [v for v in (A.PRECISIONS["binary32"], A.PRECISIONS["binary16"]) if v > tr.u]
    for u2 in lower:
        o2 = _rejudge(tr, case, rr, u2)
        if o2 is not None and not o2.failed and o2.checked > k_fail:  # it checks the failing state
            mixed = f"; theta and P are {' and '.join(tr.dtypes)}" if tr.mixed_precision else ""
            return (
                "precision-lower-than-declared",
                f"agrees with the reference to {A.precision_name(u2)} tolerances, not to "
                f"{A.precision_name(tr.u)}{mixed}",
            )
    # theta right, P a multiple of the reference's
    if out.kind == "P" and tr.P is not None and tol_p is not None:
        ag = out.agreement
        k = k_fail
        if ag is not None and k < ag.err_theta.shape[0] and np.all(ag.err_theta[: k + 1] <= tol_t[: k + 1]):
            R, C = ex.P[k], tr.P[k]
            c = float(np.sum(C * R) / max(float(np.sum(R * R)), A._TINY))
            if (
                c > 0
                and abs(c - 1.0) > 1e-6
                and float(np.linalg.norm(C - c * R)) <= MATCH * float(tol_p[k]) * max(c, 1)
            ):
                return "scaled-covariance", f"P_{k} = {c:.6g} x the reference's while theta agrees"
    return None


def _rejudge(tr: Any, case: Case, rr: Any, u2: float) -> Any:
    """The decision of the same trace held to unit roundoff ``u2`` (None if not decidable)."""
    try:
        pred = A.predict(rr.data, rr.exact, u2).certified(rr.exact)
    except (np.linalg.LinAlgError, ValueError, FloatingPointError):
        return None
    return _judge(replace(tr, u=u2), case, rr, pred, 1.0)


# -- re-running the recursion with a defect --------------------------------------------------------------
def _rerun_causes(tr: Any, case: Case, rr: Any, out: Any, k_fail: int) -> tuple[str, str] | None:
    ex = rr.exact
    tol_t, tol_p = _tols(rr)
    m = min(tr.theta.shape[0], ex.steps + 1, tol_t.shape[0])
    if tr.P is not None:
        m = min(m, tr.P.shape[0])
    k_end = min(m, max(k_fail, 1) + 9)
    if k_end < 2:
        return None
    fin = np.all(np.isfinite(tr.theta[:k_end]), axis=-1)
    if tr.P is not None:
        fin &= np.all(np.isfinite(tr.P[:k_end]), axis=(-2, -1))
    if not np.all(fin):
        k_end = int(np.flatnonzero(~fin)[0])
        if k_end < 2:
            return None
    ref_ratio = _distance(tr, ex.theta + ex.theta_lo, None if ex.P is None else ex.P + ex.P_lo, tol_t, tol_p, k_end)
    if not math.isfinite(ref_ratio) or ref_ratio <= 1.0:
        ref_ratio = max(ref_ratio, out.max_ratio if math.isfinite(out.max_ratio) else 0.0)
    best: tuple[float, str, str] | None = None
    for name, detail, run in _defects(case, rr, k_fail, tr):
        try:
            th, P = run(k_end)
        except (np.linalg.LinAlgError, ArithmeticError, ValueError, TypeError, IndexError, KeyError):
            continue
        if th is None:
            continue
        score = _distance(tr, th, P, tol_t, tol_p, k_end, floor=_rounding_floor(tr, case))
        close = score <= MATCH or score <= ref_ratio * CLOSER
        if close and score * MARGIN <= ref_ratio and (best is None or score < best[0]):
            best = (score, name, detail)
    if best is None:
        return None
    return best[1], f"{best[2]} (the trace matches it to {best[0]:.2g} tolerances; the reference: {ref_ratio:.3g})"


def _rounding_floor(tr: Any, case: Case) -> float:
    """Relative agreement expected between two runs of one recursion that round differently
    (the candidate's and a binary64 re-run): ``(2n + 2p + 2) u`` per step."""
    return (2 * case.n + 2 * case.p + 2) * max(tr.u, A.U64)


def _distance(tr: Any, th: np.ndarray, P: np.ndarray | None, tol_t, tol_p, k_end: int, floor: float = 0.0) -> float:
    """Largest error/tolerance of the trace against a trajectory over states ``1..k_end-1``; with
    ``floor``, the tolerance of state ``k`` is at least ``floor (k + 1)`` times the trajectory's
    own size (a defective run can be far larger than the reference, and its rounding with it)."""
    k_end = min(k_end, th.shape[0], tr.theta.shape[0])
    if k_end < 2:
        return math.inf
    ks = np.arange(1, k_end) + 1.0
    with np.errstate(all="ignore"):
        d = np.linalg.norm(tr.theta[1:k_end] - th[1:k_end], axis=-1)
        t = np.maximum(np.maximum(tol_t[1:k_end], floor * ks * np.linalg.norm(th[1:k_end], axis=-1)), A._TINY)
        r = d / t
        if P is not None and tr.P is not None and tol_p is not None:
            k2 = min(k_end, P.shape[0], tr.P.shape[0])
            dp = np.linalg.norm((tr.P[1:k2] - P[1:k2]).reshape(k2 - 1, -1), axis=-1)
            sp = floor * ks[: k2 - 1] * np.linalg.norm(P[1:k2].reshape(k2 - 1, -1), axis=-1)
            r[: k2 - 1] = np.maximum(r[: k2 - 1], dp / np.maximum(np.maximum(tol_p[1:k2], sp), A._TINY))
    r = np.where(np.isfinite(r), r, np.inf)
    return float(r.max()) if r.size else math.inf


def _forgetting_matrices(case: Case, rr: Any) -> np.ndarray | None:
    """The ``B_k`` the reference used (CRF ``lam^{-1/2} I``, VRF ``beta_k^{1/2} I``, RLS ``I``)."""
    B = getattr(rr.data, "B", None)
    return None if B is None else np.asarray(B, dtype=float)


def _defects(case: Case, rr: Any, k_fail: int, tr: Any) -> list[tuple[str, str, Any]]:
    """``(cause, detail, run)`` for each defect of the catalogue that applies to the case;
    ``run(k_end)`` returns ``(theta, P)`` of the defective recursion for states ``0..k_end-1``."""
    alg = case.algorithm
    out: list[tuple[str, str, Any]] = []
    if alg in _RIC:
        Bs = _forgetting_matrices(case, rr)
        if Bs is None:
            return out
        Qinv = getattr(rr.data, "Qinv", None)
        n, p = case.n, case.p
        I = np.eye(n)

        def ric(label, detail, **kw):
            out.append((label, detail, lambda k_end, kw=kw: _riccati(case, Bs, Qinv, k_end, **kw)))

        if alg == "matrix" and rr.data.theorem7 is not None and np.any(rr.data.theorem7["rank"] < n):
            ric("missing-term", "Theorem 7 without the P_{k+1} (Pi_k - I) gamma_k term of (6.18)")
        if alg != "rls":
            symmetric = bool(np.all(Bs == np.swapaxes(Bs, -1, -2)))
            inv = np.array([np.linalg.inv(B) for B in Bs]) if Bs.shape[0] else Bs
            ric("inverted-lambda", "the forgetting factor inverted", B=inv)
            ric("missing-lambda", "no forgetting at all", B=np.broadcast_to(I, Bs.shape))
            ric("missing-lambda", "the covariance not divided by lam (S_k keeps lam)", post="unforget")
            ric("lambda-twice", "the forgetting factor applied twice", post="forget")
            ric("forgetting-after-update", "forgetting after the measurement update", after=True)
            if not symmetric:
                ric("transposed-forgetting-matrix", "B_k^T P_k B_k", B=np.swapaxes(Bs, -1, -2))
            if alg == "crf":
                lam32 = float(np.float32(case.params["lam"]))
                b32 = np.broadcast_to(I / math.sqrt(lam32), Bs.shape)
                ric("parameter-rounded", f"lam rounded to binary32 ({lam32!r})", B=b32)
            if alg == "vrf" and Bs.shape[0] >= 2:
                shifted = np.concatenate([Bs[:1], Bs[:-1]])
                ric("rate-index-shifted", "beta_{k-1} used at step k", B=shifted)
        ric("old-P-in-gain", "theta_{k+1} = theta_k + P_k phi_k^T e_k", gain="old-P")
        ric("gain-sign", "theta_{k+1} = theta_k - K_k e_k", gain="sign")
        ric("stale-measurement", "update k uses (phi_{k-1}, y_{k-1})", shift="stale")
        ric("shifted-measurement", "phi_{k-1} paired with y_k", shift="phi")
        ric("shifted-measurement", "phi_k paired with y_{k-1}", shift="y")
        if p >= 2:
            ric("skipped-rows", "only the first row of phi_k used", rows="first")
            ric("skipped-rows", "only the last row of phi_k used", rows="last")
            ric("diagonal-innovation-inverse", "diag(S_k)^-1 for S_k^-1", diag=True)
        j = max(0, k_fail - 1)
        ric("skipped-update", f"update {j} skipped", skip=j)
        ric("repeated-update", f"update {j} applied twice", repeat=j)
        if tr.P is not None and case.P0 is not None and tr.P.shape[0]:
            c = float(np.sum(tr.P[0] * case.P0) / max(float(np.sum(case.P0 * case.P0)), A._TINY))
            if c > 0 and math.isfinite(c) and abs(c - 1.0) > 1e-9:
                ric("scaled-prior", f"started from {c:.6g} P_0", P0=c * case.P0)
    elif alg in ("efra", "mrls"):
        prm = case.params

        def bnd(label, detail, **kw):
            out.append((label, detail, lambda k_end, kw=kw: _bounded(case, k_end, **kw)))

        bnd("missing-term", "without + beta I", beta=0.0)
        bnd("missing-term", "without - delta P_k^2", delta=0.0)
        bnd("gain-sign", "theta_{k+1} = theta_k - K_k e_k", sign=-1.0)
        if alg == "mrls":
            bnd("swapped-parameters", "eps_k and eta_k swapped", swap=True)
        _ = prm
    elif alg == "sgd":
        out.append(("missing-term", "the oldest term of the window omitted", lambda k_end: _sgd_short(case, k_end)))
    return out


def _riccati(
    case: Case,
    Bs: np.ndarray,
    Qinv: np.ndarray | None,
    k_end: int,
    *,
    B: np.ndarray | None = None,
    gain: str = "a-priori",
    post: str = "",
    after: bool = False,
    shift: str = "",
    rows: str = "",
    diag: bool = False,
    skip: int | None = None,
    repeat: int | None = None,
    P0: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The Riccati-family recursion in binary64 with one defect (keyword), states ``0..k_end-1``."""
    Bm = Bs if B is None else B
    theta = np.array(case.theta0, dtype=float)
    P = np.array(case.P0 if P0 is None else P0, dtype=float)
    n = case.n
    ths, Ps = [theta.copy()], [P.copy()]
    k = 0
    while len(ths) < k_end and k < case.steps and k < Bm.shape[0]:
        reps = 0 if k == skip else (2 if k == repeat else 1)
        for _ in range(reps):
            kp = k if shift not in ("stale", "phi") else max(k - 1, 0)
            ky = k if shift not in ("stale", "y") else max(k - 1, 0)
            phi, y = case.phis[kp], case.ys[ky]
            C = np.eye(phi.shape[0]) if Qinv is None else Qinv[k]
            if shift == "stale" and k == 0:
                continue
            if rows:
                r = slice(0, 1) if rows == "first" else slice(phi.shape[0] - 1, phi.shape[0])
                phi, y, C = phi[r], y[r], C[r, r]
            Bk = Bm[k]
            e = y - phi @ theta
            L = P if after else Bk @ P @ Bk.T
            G = L @ phi.T
            S = C + phi @ G
            Sinv = np.diag(1.0 / np.diag(S)) if diag else np.linalg.inv(S)
            Kg = G @ Sinv
            Pn = L - Kg @ G.T
            Pn = 0.5 * (Pn + Pn.T)
            if after:
                Pn = Bk @ Pn @ Bk.T
            if post in ("forget", "unforget"):
                Bo = Bs[k] if post == "forget" else np.linalg.inv(Bs[k])
                Pn = Bo @ Pn @ Bo.T
            if gain == "old-P":
                W = np.linalg.inv(C)
                theta = theta + P @ phi.T @ W @ e
            elif gain == "sign":
                theta = theta - Kg @ e
            elif after:
                theta = theta + Pn @ phi.T @ np.linalg.inv(C) @ e
            else:
                theta = theta + Kg @ e
            P = Pn
        ths.append(theta.copy())
        Ps.append(P.copy())
        k += 1
    _ = n
    return np.array(ths), np.array(Ps)


def _bounded(
    case: Case,
    k_end: int,
    *,
    beta: float | None = None,
    delta: float | None = None,
    sign: float = 1.0,
    swap: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """EFRA (3.9)-(3.10) / MRLS (3.17)-(3.18) in binary64 with a term dropped or parameters swapped."""
    prm = case.params
    a, g = float(prm["alpha"]), float(prm["gamma"])
    b = float(prm["beta"]) if beta is None else beta
    d = float(prm["delta"]) if delta is None else delta
    K = case.steps
    eps = np.broadcast_to(np.asarray(prm.get("eps", 1.0), dtype=float), (K,))
    eta = np.broadcast_to(np.asarray(prm.get("eta", 1.0), dtype=float), (K,))
    if swap:
        eps, eta = eta, eps
    theta = np.array(case.theta0, dtype=float)
    P = np.array(case.P0, dtype=float)
    n = case.n
    ths, Ps = [theta.copy()], [P.copy()]
    for k in range(min(K, k_end - 1)):
        phi, y = case.phis[k], case.ys[k]
        e = y - phi @ theta
        G = P @ phi.T
        P2 = 0.5 * (P @ P + (P @ P).T)
        if case.algorithm == "efra":
            s = 1.0 + float((phi @ G)[0, 0])
            theta = theta + sign * (G[:, 0] * (a * e[0] / s))
            Pn = (1.0 + g) * P - a * (G @ G.T) / s + b * np.eye(n) - d * P2
        else:
            S = phi @ G + eps[k] * np.eye(phi.shape[0])
            Kg = G @ np.linalg.inv(S)
            theta = theta + sign * eta[k] * (Kg @ e)
            Pn = g * P - a * (Kg @ G.T) + b * np.eye(n) - d * P2
        P = 0.5 * (Pn + Pn.T)
        ths.append(theta.copy())
        Ps.append(P.copy())
    return np.array(ths), np.array(Ps)


def _sgd_short(case: Case, k_end: int) -> tuple[np.ndarray, None]:
    """SGD (8.5) with the oldest term of every window omitted (the project's estimator, window - 1)."""
    import estimators as E

    K = min(case.steps, k_end - 1)
    w = case.params.get("window", 0)
    win = np.minimum(np.arange(case.steps), w) if np.ndim(w) == 0 else np.asarray(w, dtype=int)
    short = np.maximum(np.asarray(win[:K], dtype=int) - 1, 0)
    mu = case.params["mu"]
    mu = mu[:K] if isinstance(mu, np.ndarray) and mu.ndim == 1 else mu
    kw = {"mu": mu, "window": short.astype(float)}
    if case.params.get("weights") is not None:
        kw["weights"] = case.params["weights"]
    est = E.SGD(np.array(case.theta0, dtype=float), **kw)
    ths = [np.array(est.theta)]
    for k in range(K):
        est.update(case.phis[k], case.ys[k])
        ths.append(np.array(est.theta))
    return np.array(ths), None


# -- extras ---------------------------------------------------------------------------------------------
def _residual_cause(tr: Any, case: Case) -> tuple[str, str]:
    res = tr.extra_array("residual")
    K = min(tr.updates, tr.theta.shape[0] - 1)
    if res is not None and K >= 1 and res[:K].size == K * case.p:
        post = case.ys[:K] - np.einsum("kpn,kn->kp", case.phis[:K], tr.theta[1 : K + 1])
        r = res[:K].reshape(K, case.p)
        scale = np.maximum(np.abs(post), 1e-300)
        if np.all(np.abs(r - post) <= 1e-9 * scale + 1e-300):
            return "a-posteriori-residual", "the reported residual is y_k - phi_k theta_{k+1}"
    return _STRUCTURAL["residual"]


def _law_cause(tr: Any, case: Case) -> tuple[str, str]:
    law = case.params.get("beta") if case.algorithm == "vrf" else getattr(case.params.get("B"), "beta", None)
    b = tr.extra_array("beta")
    if isinstance(law, FL.WindowedResidual) and b is not None:
        K = min(b.shape[0], tr.theta.shape[0], case.steps)
        # E'_tau = sqrt(tau / (tau + 1)) E_tau: the same law with rescaled eta, gamma and threshold
        c = math.sqrt(law.tau / (law.tau + 1.0))
        alt = FL.WindowedResidual(law.eta * c, law.gamma / c, law.tau, law.threshold / c)
        lc = A.check_law(alt, tr.theta[:K], case.phis[:K], case.ys[:K], b.reshape(-1)[:K], tr.u)
        if lc.ok:
            return "window-divisor", "(4.29) evaluated with the divisor tau + 1"
    return _STRUCTURAL["law"]


@dataclass(frozen=True)
class VDF:
    """The parameters of a VDF rule without its range checks (``lam > 1`` models an inverted one)."""

    lam: float
    eps: float


def _rule_cause(tr: Any, case: Case) -> tuple[str, str]:
    rule = case.params.get("B")
    Bt = tr.extra_array("B")
    if isinstance(rule, FM.VDF) and Bt is not None and tr.P is not None:
        K = min(Bt.shape[0], tr.P.shape[0], case.steps)
        inv = VDF(1.0 / float(rule.lam), float(rule.eps)) if rule.lam > 0 else None
        if inv is not None:
            rc = A.check_rule(inv, tr.P[:K], case.phis[:K], Bt.reshape(-1, case.n, case.n)[:K], tr.u)
            if rc.ok:
                return "inverted-lambda", "VDF (6.30) with Lambdabar_k instead of its inverse"
    return _STRUCTURAL["rule"]
