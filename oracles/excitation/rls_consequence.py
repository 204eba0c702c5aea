"""What a classification means for RLS: the error recursion (7.9)-(7.10) on the sequence.

With ``S_k = phi_k^T phi_k`` and no noise, RLS (7.7)-(7.8) moves its error
``theta~_k = theta_k - theta`` by (7.9) ``theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k`` with (7.10)
``P_{k+1}^{-1} = P_k^{-1} + S_k`` (closed forms (7.11)-(7.12)).  :func:`error_trajectory` runs
this recursion once over a number backend (exact rationals, or Arb balls when the weights are
irrational) and, as an independent cross-check, the covariance-form reference
:class:`oracles.numerics.reference.RLS` on regressors ``phi_k`` with ``phi_k^T phi_k = S_k`` (Arb) and
``y_k = 0`` (true ``theta = 0``, so ``theta_k = theta~_k``).

:func:`consequence` turns a file's certificates into the statement they imply:

* **not GAS** (a refutation of (7.15) along ``x`` with ``sum_k x^T S_k x <= B``, or of GPE-2 /
  GPE-1 along ``x``): with ``theta~_0 = P_0 x`` the error never falls below
  ``|x|^3 / (x^T P_0^{-1} x + B)``, because ``theta~_k = P_k x`` (7.11) and, by Cauchy-Schwarz,
  ``x^T P_k x >= |x|^4 / (x^T P_k^{-1} x)`` with ``x^T P_k^{-1} x <= x^T P_0^{-1} x + B`` (7.12);
  the bound is stated squared (a rational) and checked against the computed trajectory.
* **GAS** (a WPE certificate with its BIP and lower bound): ``lambda_min(sum_{k<=n} S_k) >=
  mu sum_{W_m subset [0, n]} lower(m)`` (the display after Definition 10), listed at a few ``n``
  beside the certified ``lambda_min`` of the exact partial sums, and the error bound
  ``|theta~_k| <= |P_0^{-1} theta~_0| / (lambda_min(P_0^{-1}) + lambda_min(sum_{i<k} S_i))``
  (Theorem 10), checked against the computed trajectory.

:func:`verify_consequence` (the checker) re-derives the proved part -- the bound of "not GAS"
from a verified refutation, "GAS" from a verified WPE certificate -- and recomputes the first
steps of (7.9)-(7.10) against the bound; the trajectories and the growth table are the computed
illustration of that statement (decimal text), not further claims.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint

from oracles.excitation import linalg as L
from oracles.excitation import series as SR
from oracles.excitation.kernel import Certificate, Kernel, _bip, bip_windows
from oracles.excitation.sequences import ExcitationFormatError, Family
from oracles.numerics import exact as X
from oracles.numerics.backends import ArbBackend, ExactBackend
from oracles.numerics.exact import parse_exact

__all__ = ["error_step", "error_trajectory", "consequence", "verify_consequence", "direction_witness"]

_PREC = 256


def _dec(x: Any, digits: int = 12) -> str:
    if isinstance(x, Fraction):
        return f"{float(x):.{digits}g}"
    return x.str(digits, radius=False)


def error_step(b: Any, theta: Any, Pinv: Any, S: Any) -> tuple[Any, Any]:
    """One step of the RLS error recursion as printed, over the backend ``b``: (7.10)
    ``P_{k+1}^{-1} = P_k^{-1} + S_k`` and (7.9) ``theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k``.
    Returns ``(theta~_{k+1}, P_{k+1}^{-1})`` (backend matrices; ``theta`` a column)."""
    Pn = b.add(Pinv, S)  # (7.10)
    return b.solve(Pn, b.mul(Pinv, theta)), Pn  # (7.9)


def error_trajectory(
    family: Family, theta0: tuple[Fraction, ...], K: int, *, P0: L.QMat | None = None
) -> tuple[list[Any], str]:
    """``|theta~_k|^2`` for ``k = 0..K``.

    Exact rationals when every ``S_k`` is rational: the recursion (7.9)-(7.10) step by step.
    Otherwise Arb (``PREC = 256`` bits): its solution (7.11)-(7.12),
    ``theta~_k = (P_0^{-1} + sum_{i<k} S_i)^{-1} P_0^{-1} theta~_0``, solved afresh at every ``k``
    (iterating (7.9) on balls would widen them by the wrapping effect of each solve).  Returns the
    values and the backend name."""
    n = family.n
    P0 = P0 or L.eye(n)
    pre = family.prefix(K)
    exact = pre.exact
    b = ExactBackend() if exact else ArbBackend(prec=_PREC)
    out = []
    with b.scope():
        Pinv0 = b.inv(b.matrix([[b.num(x) for x in r] for r in P0]))
        th0 = b.matrix([[b.num(v)] for v in theta0])
        th = th0
        out.append(_sq(b, th))
        Pinv = Pinv0
        rhs = b.mul(Pinv0, th0)
        for M in pre.mats:
            Sm = b.matrix([[b.num(x) for x in r] for r in M]) if not isinstance(M, flint.arb_mat) else M
            if exact:
                th, Pn = error_step(b, th, Pinv, Sm)  # (7.9)-(7.10)
            else:
                Pn = b.add(Pinv, Sm)  # (7.10)
                th = b.solve(Pn, rhs)  # (7.11)-(7.12)
            Pinv = Pn
            out.append(_sq(b, th))
    return out, b.name


def _sq(b: Any, th: Any) -> Any:
    vals = [b.entry(th, i, 0) for i in range(b.shape(th)[0])]
    s = vals[0] * vals[0]
    for v in vals[1:]:
        s = s + v * v
    return parse_exact(s) if isinstance(s, flint.fmpq) else s


def reference_rls(family: Family, theta0: tuple[Fraction, ...], K: int, *, P0: L.QMat | None = None) -> list[flint.arb]:
    """``|theta_k|^2`` of :class:`oracles.numerics.reference.RLS` (Arb, covariance form (7.7)-(7.8)) on
    ``phi_k`` with ``phi_k^T phi_k = S_k`` and ``y_k = 0``."""
    from oracles.numerics.reference import RLS

    n = family.n
    P0 = P0 or L.eye(n)
    rows = family.max_rows()
    ref = RLS([str(v) for v in theta0], [[str(x) for x in r] for r in P0], backend=ArbBackend(prec=_PREC))
    out = []
    with ref.backend.scope():
        out.append(sum((t * t for t in ref.theta), flint.arb(0)))
        for k in range(K):
            phi = family.regressor(k, rows=rows)
            ref.update(phi, [0] * rows)
            out.append(sum((t * t for t in ref.theta), flint.arb(0)))
    return out


def direction_witness(
    kernel: Kernel, certs: dict[str, Certificate]
) -> tuple[str, tuple[Fraction, ...], Fraction] | None:
    """``(class, x, B)`` with ``sum_k x^T S_k x <= B`` from the file's refutations: a
    summable direction (7.15 / WPE / ...), a weighted-summable one (GPE-2; ``sum q <= sum (k+1) q``)
    or an annihilated one (GPE-1; ``B`` the exact sum over the initial steps)."""
    for c in certs.values():
        if c.holds or c.method not in ("summable-direction", "weighted-summable-direction", "annihilated-direction"):
            continue
        v = kernel.verify(c)
        if not v.ok:
            continue
        x = tuple(parse_exact(t) for t in (c.data["x"] if isinstance(c.data["x"], list) else [c.data["x"]]))
        if c.method == "annihilated-direction":
            K = int(c.data["from"])
            B = sum((L.quad(M, x) for M in kernel.f.prefix(K).mats), Fraction(0)) if K else Fraction(0)
        else:
            B = parse_exact(c.data["bound"])
        return c.cls, x, B
    return None


def _growth_rows(kernel: Kernel, cert: Certificate, K: int) -> list[list[str]]:
    f = kernel.f
    bip = _bip(cert.data["bip"], "bip", f)
    mu = parse_exact(cert.data["mu"])
    lower = SR.MonoSum.from_json(cert.data["lower"])
    wins = bip_windows(bip if bip["kind"] != "dyadic" else bip["of"], f, 4096, limit=K)
    rows = []
    cum = L.zeros(f.n)
    pre = f.prefix(K)
    marks = {2**i - 1 for i in range(1, 30)} | {K - 1}
    acc = flint.arb(0)
    done = 0
    exact_ok = pre.exact
    for nidx in range(K):
        cum = L.add(cum, pre.mats[nidx]) if exact_ok else cum
        while done < len(wins) and wins[done][1] <= nidx:
            with flint.ctx.workprec(SR.PREC):
                acc += lower.arb(done)
            done += 1
        if nidx in marks:
            with flint.ctx.workprec(SR.PREC):
                cert_lb = SR.lower_fraction(SR.arb_of(mu) * acc)
            lam = L.lambda_min_bounds(cum)[0] if exact_ok else None
            rows.append([nidx, _dec(cert_lb), _dec(lam) if lam is not None else "-"])
    return rows


def consequence(
    family: Family, certs: dict[str, Certificate], *, K: int = 64, P0: L.QMat | None = None
) -> dict[str, Any]:
    """The RLS consequence of the certificates (see the module docstring), as a JSON-ready dict."""
    n = family.n
    P0 = P0 or L.eye(n)
    kernel = Kernel(family, {(c.cls, c.holds): c for c in certs.values()})
    wit = direction_witness(kernel, certs)
    out: dict[str, Any] = {"recursion": "(7.9)-(7.10)", "P0": L.mat_text(P0), "steps": K}
    if wit is not None:
        cls, x, B = wit
        th0 = tuple(sum((P0[i][j] * x[j] for j in range(n)), Fraction(0)) for i in range(n))
        Pinv0 = _qinv(P0)
        nx = sum((v * v for v in x), Fraction(0))
        delta_sq = nx**3 / (L.quad(Pinv0, x) + B) ** 2
        traj, bname = error_trajectory(family, th0, K, P0=P0)
        ref = reference_rls(family, th0, min(K, 24), P0=P0)
        agree = all(_overlap(a, r) for a, r in zip(traj, ref))
        ok = all(_ge(v, delta_sq) for v in traj)
        out.update(
            {
                "kind": "not GAS",
                "from": cls,
                "x": [str(v) for v in x],
                "sum_bound": str(B),
                "theta0_tilde": [str(v) for v in th0],
                "error_lower_bound_sq": str(delta_sq),
                "statement": (
                    f"for theta~_0 = P_0 x, |theta~_k|^2 >= {float(delta_sq):.6g} for every k: the RLS error does not "
                    "go to 0, so (7.9)-(7.10) is not GAS (Theorem 10)"
                ),
                "backend": bname,
                "trajectory_sq": [[k, _dec(v)] for k, v in enumerate(traj) if k in _marks(K)],
                "trajectory_above_bound": ok,
                "reference_rls_agrees": agree,
            }
        )
        return out
    w = certs.get("WPE")
    if w is not None and w.holds and w.method == "bip" and kernel.verify(w).ok:
        th0 = tuple(Fraction(1) for _ in range(n))
        traj, bname = error_trajectory(family, th0, K, P0=P0)
        ref = reference_rls(family, th0, min(K, 24), P0=P0)
        rows = _growth_rows(kernel, w, K)
        out.update(
            {
                "kind": "GAS",
                "from": "WPE",
                "theta0_tilde": [str(v) for v in th0],
                "statement": (
                    "lambda_min(sum_{k<=n} S_k) >= mu sum of lower(m) over the windows inside 0..n -> inf, so "
                    "|theta~_k| <= |P_0^{-1} theta~_0| / (lambda_min(P_0^{-1}) + lambda_min(sum_{i<k} S_i)) -> 0"
                ),
                "lambda_min_growth": {
                    "columns": ["n", "bound from the certificate", "certified lambda_min"],
                    "rows": rows,
                },
                "backend": bname,
                "trajectory_sq": [[k, _dec(v)] for k, v in enumerate(traj) if k in _marks(K)],
                "reference_rls_agrees": all(_overlap(a, r) for a, r in zip(traj, ref)),
            }
        )
        return out
    out["kind"] = "none"
    out["statement"] = "no certificate decides (7.15)"
    return out


def _marks(K: int) -> set[int]:
    return {0, K} | {2**i for i in range(20) if 2**i < K} | {K // 2}


def _qinv(A: L.QMat) -> L.QMat:
    return X.qrows(X.qmat(A).inv())


def _ge(v: Any, q: Fraction) -> bool:
    if isinstance(v, Fraction):
        return v >= q
    return bool(v >= SR.arb_of(q))


def _overlap(a: Any, b: flint.arb) -> bool:
    a = SR.arb_of(a) if isinstance(a, Fraction) else a
    return bool(a.overlaps(b))


def verify_consequence(family: Family, obj: Any, kernel: Kernel, path: str) -> tuple[bool, str, list[str]]:
    """Check a ``consequence`` section: its bound recomputed from a verified certificate, and the
    first steps of (7.9)-(7.10) recomputed against it."""
    if not isinstance(obj, dict) or "kind" not in obj:
        raise ExcitationFormatError(path, "expected an object with a kind")
    kind = obj["kind"]
    if kind == "none":
        return True, "nothing claimed", []
    if kind == "not GAS":
        certs = {c.cls: c for c in kernel.certs.values()}
        wit = direction_witness(kernel, certs)
        if wit is None:
            return False, "no verified refutation along a direction supports 'not GAS'", []
        cls, x, B = wit
        try:
            claimed = parse_exact(obj["error_lower_bound_sq"])
            P0 = L.qmat(obj["P0"])
            th0 = tuple(parse_exact(v) for v in obj["theta0_tilde"])
        except (KeyError, ValueError, TypeError) as exc:
            raise ExcitationFormatError(path, f"bad field: {exc}") from None
        n = family.n
        if len(P0) != n or any(len(r) != n for r in P0) or not L.is_pd(P0):
            raise ExcitationFormatError(f"{path}.P0", f"expected a {n}x{n} positive-definite matrix")
        want_th0 = tuple(sum((P0[i][j] * x[j] for j in range(n)), Fraction(0)) for i in range(n))
        if th0 != want_th0:
            return False, "theta0_tilde is not P_0 x for the certificate's x", []
        nx = sum((v * v for v in x), Fraction(0))
        bound = nx**3 / (L.quad(_qinv(P0), x) + B) ** 2
        if claimed > bound:
            return False, f"the claimed bound {claimed} exceeds |x|^6 / (x^T P_0^-1 x + B)^2 = {bound}", []
        traj, _ = error_trajectory(family, th0, 16, P0=P0)
        if not all(_ge(v, claimed) for v in traj):
            return False, "the recomputed error falls below the claimed bound (a bug)", []
        return True, "established", [f"from {cls}: |theta~_k|^2 >= {float(claimed):.6g} for all k"]
    if kind == "GAS":
        w = kernel.certs.get(("WPE", True))
        if w is None or not kernel.verify(w).ok:
            return False, "no verified WPE certificate supports 'GAS'", []
        return True, "established", ["GAS by Theorem 10 from the WPE certificate"]
    raise ExcitationFormatError(f"{path}.kind", f"unknown kind {kind!r}")
