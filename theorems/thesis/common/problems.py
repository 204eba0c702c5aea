"""Chapters 2 and 4 as printed: the recursions, costs and sums, in exact rational arithmetic.

Everything here is written from the printed text -- (2.11)-(2.18), (4.1)-(4.15), (4.4), the sums
``s_{l,j}, s_{u,j}, q_{l,j}, q_{u,j}`` of Theorem 6 and ``xi(k, N)`` of section 4.2 -- over flint
``fmpq_mat`` (no rounding), never through :mod:`estimators`, which embodies readings.  Where the
print is ambiguous the function says which reading it implements.

Inputs of relations are dicts of exact numbers and nested lists (see :func:`problem`): ``P0``
(n x n), ``theta0``, ``theta`` (n), ``phis`` (K x p x n), ``ys`` (K x p), ``betas`` (forgetting
rates), ``N`` (window), ``alpha`` (lower bound of (4.16)), ``lam``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics import recursions as R
from oracles.numerics.backends import ExactBackend
from oracles.numerics.exact import is_psd, parse_exact, qmat, qvec, sqnorm
from oracles.numerics.exact import to_float as fl
from oracles.numerics.exact import to_fmpq as fq
from theorems.engine.claims import Measure

__all__ = [
    "Problem",
    "given_data",
    "vrf_errors",
    "M_sum",
    "problem",
    "eye",
    "outer",
    "rls_step",
    "crf_step",
    "vrf_step",
    "vrf_run",
    "rho_seq",
    "xi",
    "s_l",
    "s_u",
    "q_l",
    "q_u",
    "stationarity",
    "worst",
    "fq",
    "fl",
    "PERSISTENT_KINDS",
    "SHORT",
    "scaled_problems",
]

Q = flint.fmpq
M = flint.fmpq_mat


def eye(n: int) -> flint.fmpq_mat:
    return M([[1 if i == j else 0 for j in range(n)] for i in range(n)])


def outer(phi: flint.fmpq_mat) -> flint.fmpq_mat:
    """``phi^T phi``."""
    return phi.transpose() * phi


@dataclass
class Problem:
    """Exact data of an RLS/VRF problem, parsed from a relation's inputs."""

    n: int
    p: int
    K: int
    P0: flint.fmpq_mat | None
    theta0: flint.fmpq_mat | None
    theta: flint.fmpq_mat | None
    phis: list[flint.fmpq_mat]
    ys: list[flint.fmpq_mat]
    betas: list[flint.fmpq]
    N: int | None
    alpha: flint.fmpq | None
    raw: Mapping[str, Any]

    @property
    def P0inv(self) -> flint.fmpq_mat:
        assert self.P0 is not None
        return self.P0.inv()


class Outside(Exception):
    """The inputs break a hypothesis (its printed name is the message)."""


def problem(
    inputs: Mapping[str, Any],
    *,
    need_pd: bool = True,
    noise_free: bool = False,
    beta_ge_1: bool = False,
    beta_positive: bool = False,
    persistent: bool = False,
) -> Problem:
    """Parse and validate the inputs; raise :class:`Outside` naming a broken hypothesis.

    ``noise_free``: ``y_k = phi_k theta`` (ys computed, as in Theorems 1 and 4).  ``persistent``:
    ``alpha > 0`` and (4.16) for every complete window of the data, decided exactly.
    """
    phis = [qmat(ph) for ph in inputs.get("phis", [])]
    n = phis[0].ncols() if phis else len(inputs["theta0"]) if "theta0" in inputs else len(inputs["P0"])
    p = phis[0].nrows() if phis else 1
    P0 = qmat(inputs["P0"]) if "P0" in inputs else None
    if P0 is not None and need_pd:
        if P0 != P0.transpose():
            raise Outside("P_0 symmetric")
        if not is_psd(P0) or P0.det() == 0:
            raise Outside("P_0 in P^n (positive definite)")
    theta0 = qvec(inputs["theta0"]) if "theta0" in inputs else None
    theta = qvec(inputs["theta"]) if "theta" in inputs else None
    if noise_free:
        assert theta is not None
        ys = [ph * theta for ph in phis]
    else:
        ys = [qvec(y) for y in inputs.get("ys", [])]
    betas = [fq(b) for b in inputs.get("betas", [])]
    if beta_positive and any(b <= 0 for b in betas):
        raise Outside("beta_k > 0")
    if beta_ge_1 and any(b < 1 for b in betas):
        raise Outside("beta_k >= 1")
    N = int(Fraction(inputs["N"])) if "N" in inputs else None
    alpha = fq(inputs["alpha"]) if "alpha" in inputs else None
    if persistent:
        from theorems.thesis.common.rls_hypotheses import pe_lower_bound_cached

        if alpha is None or N is None or alpha <= 0:
            raise Outside("(4.16) persistent: alpha > 0")
        if not pe_lower_bound_cached(inputs["phis"], N, parse_exact(alpha)):
            raise Outside("(4.16) persistent: alpha I <= sum_{i=0}^N phi_{i+j}^T phi_{i+j} on every window")
    return Problem(n, p, len(phis), P0, theta0, theta, phis, ys, betas, N, alpha, inputs)


def guarded(fn: Callable[..., Measure]) -> Callable[..., Measure]:
    """Turn :class:`Outside` raised while parsing into ``Measure(outside=...)``."""

    def wrap(b: Any, inputs: Mapping[str, Any]) -> Measure:
        try:
            return fn(b, inputs)
        except Outside as exc:
            return Measure(outside=str(exc))

    wrap.__name__ = getattr(fn, "__name__", "relation")
    wrap.__doc__ = fn.__doc__
    return wrap


# ---- the printed recursions, in exact rationals (written once in oracles.numerics.recursions) -------------
EXACT = ExactBackend()


def rls_step(P: flint.fmpq_mat, phi: flint.fmpq_mat) -> flint.fmpq_mat:
    """(2.15)/(2.18) with ``I_p``: :func:`oracles.numerics.recursions.rls_covariance` in exact rationals."""
    return R.rls_covariance(EXACT, P, phi)


def crf_step(theta: Any, P: Any, phi: Any, y: Any, lam: flint.fmpq) -> tuple[Any, Any]:
    """Proposition 1 (4.2)-(4.3) as printed: :func:`oracles.numerics.recursions.crf_proposition1`, exactly."""
    return R.crf_proposition1(EXACT, theta, P, phi, y, lam=EXACT.num(lam))


def vrf_step(theta: Any, P: Any, phi: Any, y: Any, beta: flint.fmpq) -> tuple[Any, Any]:
    """Theorem 3 (4.11)-(4.13) as printed: :func:`oracles.numerics.recursions.vrf_theorem3`, exactly."""
    return R.vrf_theorem3(EXACT, theta, P, phi, y, beta=EXACT.num(beta))


def vrf_run(pr: Problem, K: int | None = None) -> tuple[list[Any], list[Any]]:
    """``theta_0..theta_K``, ``P_0..P_K`` by (4.11)-(4.13) (``beta_k = 1``: RLS (2.17)-(2.18))."""
    K = pr.K if K is None else K
    th, P = pr.theta0, pr.P0
    thetas, Ps = [th], [P]
    for k in range(K):
        b = pr.betas[k] if pr.betas else Q(1)
        th, P = vrf_step(th, P, pr.phis[k], pr.ys[k], b)
        thetas.append(th)
        Ps.append(P)
    return thetas, Ps


# ---- (4.4) and the sums of Lemma 2 / Theorem 6 -----------------------------------------------------
def rho_seq(betas: Sequence[Any]) -> list[flint.fmpq]:
    """(4.4): ``rho_k = prod_{i=0}^k beta_i`` for ``k = 0..len-1`` (``rho_{-1} = 1``)."""
    out, r = [], Q(1)
    for b in betas:
        r = r * fq(b) if not isinstance(b, flint.fmpq) else r * b
        out.append(r)
    return out


def rho_at(rho: Sequence[Any], i: int) -> flint.fmpq:
    """``rho_i`` with ``rho_{-1} = 1``."""
    if i == -1:
        return Q(1)
    if i >= len(rho):
        raise IndexError(f"rho_{i} needs beta_0..beta_{i} ({len(rho)} given)")
    return rho[i]


def xi(k: int, N: int) -> int:
    """Section 4.2: ``xi(k, N) = floor(k / (N + 1))``."""
    return k // (N + 1)


def s_l(j: int, rho: Sequence[Any], N: int) -> flint.fmpq:
    """``s_{l,j} = sum_{i=0}^{j-1} rho_{i(N+1)}`` (Theorem 6; ``l_{j-1}`` of Lemma 2 with ``a = rho``)."""
    return sum((rho_at(rho, i * (N + 1)) for i in range(j)), Q(0))


def s_u(j: int, rho: Sequence[Any], N: int) -> flint.fmpq:
    """``s_{u,j} = sum_{i=0}^{j} rho_{i(N+1)+N}``."""
    return sum((rho_at(rho, i * (N + 1) + N) for i in range(j + 1)), Q(0))


def q_l(j: int, rho: Sequence[Any], N: int) -> flint.fmpq:
    """``q_{l,j} = sum_{i=0}^{j-1} rho_{i(N+1)}^2``."""
    return sum((rho_at(rho, i * (N + 1)) ** 2 for i in range(j)), Q(0))


def q_u(j: int, rho: Sequence[Any], N: int) -> flint.fmpq:
    """``q_{u,j} = sum_{i=0}^{j} rho_{i(N+1)+N}^2``."""
    return sum((rho_at(rho, i * (N + 1) + N) ** 2 for i in range(j + 1)), Q(0))


# ---- costs ------------------------------------------------------------------------------------------
def quad(v: flint.fmpq_mat, A: flint.fmpq_mat) -> flint.fmpq:
    """``v^T A v``."""
    return (v.transpose() * A * v)[0, 0]


def stationarity(J: Callable[[flint.fmpq_mat], flint.fmpq], theta: flint.fmpq_mat) -> flint.fmpq:
    """``sum_j (J(theta + e_j) - J(theta - e_j))^2``: zero iff ``theta`` is a stationary point of the
    quadratic ``J`` (for a quadratic the symmetric difference is exactly twice the gradient), i.e.
    for a strictly convex quadratic iff ``theta`` is its minimiser.  ``J`` is evaluated as printed."""
    n = theta.nrows()
    tot = Q(0)
    for j in range(n):
        e = M([[1 if i == j else 0] for i in range(n)])
        d = J(theta + e) - J(theta - e)
        tot += d * d
    return tot


def worst(items: Sequence[tuple[Any, Any, Any, Mapping[str, Any]]], test: str = ">=0") -> Measure:
    """The relation over several instances (steps ``k``, indices ``i``): ``items`` are
    ``(margin, lhs, rhs, extra quantities)``; the margin reported is the smallest (rigorous: an
    Arb ``min`` over all, or the exact minimum), with the quantities of the tightest instance."""
    if not items:
        return Measure(outside="no instance of the relation in the data (horizon too short)", test=test)
    exact = all(isinstance(m, flint.fmpq) for m, *_ in items)

    def scale(it: Any) -> float:
        s = abs(fl(it[1])) + abs(fl(it[2]))
        return s if s > 0 else 1.0

    def slack(i: int) -> float:
        m, sc = fl(items[i][0]), scale(items[i])
        v = m / sc if sc != float("inf") else (0.0 if m == 0 else (1.0 if m > 0 else -1.0))
        return v if v == v else 0.0  # NaN (inf/inf) -> 0

    j = min(range(len(items)), key=slack)
    if exact:
        m = min(it[0] for it in items)
    else:
        m = None
        for it in items:
            a = it[0] if isinstance(it[0], flint.arb) else flint.arb(it[0])
            m = a if m is None else m.min(a)
    mj, lhs, rhs, extra = items[j]
    q = {"lhs": lhs, "rhs": rhs, **extra, "instances": len(items)}
    return Measure(margin=m, test=test, quantities=q, scale=scale(items[j]))


def sqn(v: flint.fmpq_mat) -> flint.fmpq:
    return sqnorm(v)


# ---- strategies of whole problems (exact inputs) ----------------------------------------------------
def problems(
    *,
    n: tuple[int, int] = (1, 3),
    p: tuple[int, int] = (1, 2),
    length: tuple[int, int] = (1, 8),
    window: tuple[int, int] = (0, 4),
    kinds: tuple[str, ...] | None = None,
    betas: str | None = None,
    beta_extra: int = 0,
    allow_below_one: bool = False,
    ys: bool = True,
    theta: bool = False,
    decades: int = 3,
    extra: Mapping[str, Any] | None = None,
    square: bool = False,
) -> Any:
    """Exact problems ``{"P0", "theta0", "phis", "N", "alpha"[, "ys"][, "theta"][, "betas"]}``.

    ``betas``: ``None`` (no forgetting rates), ``"any"`` (every kind of
    :func:`theorems.maths.sequences.forgetting_rates`) or a kind; ``beta_extra`` more rates than data
    (the sums ``s_u``, ``q_u`` of Theorem 6 look ahead to ``rho_{xi(k,N)(N+1)+N}``); ``square``: ``p = n``
    (``n`` drawn from its range).
    """
    from hypothesis import strategies as st

    from theorems.maths import sequences as SQ

    kw = {} if kinds is None else {"kinds": kinds}

    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        if square:
            m = draw(st.integers(*n))
            reg = draw(SQ.regressor_sequences(m, m, length=length, window=window, **kw))
        else:
            reg = draw(SQ.regressor_sequences(n, p, length=length, window=window, **kw))
        nn, pp, K = reg["n"], reg["p"], len(reg["phis"])
        out: dict[str, Any] = {
            "P0": draw(SQ.spd_matrices(nn, decades=decades)),
            "theta0": draw(SQ.vectors(nn)),
            "phis": reg["phis"],
            "N": reg["N"],
            "alpha": reg["alpha"],
        }
        if theta:
            out["theta"] = draw(SQ.vectors(nn))
        if ys:
            out["ys"] = [draw(SQ.vectors(pp)) for _ in range(K)]
        if betas is not None:
            ks = SQ.RATE_KINDS if betas == "any" else (betas,)
            out["betas"] = draw(
                SQ.forgetting_rates(
                    K + beta_extra + (reg["N"] + 1 if beta_extra else 0), kinds=ks, allow_below_one=allow_below_one
                )
            )
        if extra:
            for k, s in extra.items():
                out[k] = draw(s)
        return out

    return build()


#: horizons of the termwise justifications of limsup displays (their failures come at small k): 10/20/40
SHORT = (10, 20, 40)
#: regressor kinds for claims about persistent data (``"subspace"`` is never persistent; ``"cyclic"``,
#: persistent by construction, is drawn twice as often as the others)
PERSISTENT_KINDS = ("cyclic", "cyclic", "integer", "oracle")


def scaled_problems(
    *,
    length: tuple[int, int, int] = (8, 50, 100),
    window: tuple[int, int, int] = (3, 12, 24),
    min_length: int = 2,
    min_window: int = 1,
    **kw: Any,
) -> Any:
    """A strategy factory ``ctx -> problems(...)`` (for :class:`~theorems.engine.sources.Fuzzed`) whose horizon and window grow with the budget
    (the termwise justifications of limsup displays use ``length=SHORT``):
    up to ``length[tier]`` regressors (50 at the standard budget, so trajectory claims reach long
    horizons) and windows ``N`` in ``min_window..window[tier]`` (Definition 3: ``N >= 1``; the
    longest windows the horizon allows). """

    kw.setdefault("kinds", PERSISTENT_KINDS)

    def factory(ctx: Any) -> Any:
        budget = ctx.budget
        return problems(length=(min_length, budget.scaled(*length)), window=(min_window, budget.scaled(*window)), **kw)

    return factory


EXACT_FUZZ = "hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)"
ARB_FUZZ = (
    "hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial)"
)


# ---- data and sums shared by the claims of chapter 4 ------------------------------------------------
def given_data(K: int, beta: str) -> dict[str, Any]:
    """The given persistent sequence (phi cycling [1 0], [0 1], [1 1]; N = 2, alpha = 1) with beta_k
    = 2 (``"crf"``), 1 + 1/(k+1) (``"harmonic"``) or 1 (``"rls"``)."""
    from fractions import Fraction

    cyc = [[[1, 0]], [[0, 1]], [[1, 1]]]
    betas = {
        "crf": [Fraction(2)] * K,
        "harmonic": [1 + Fraction(1, k + 1) for k in range(K)],
        "rls": [Fraction(1)] * K,
    }[beta]
    return {
        "P0": [[1, 0], [0, 1]],
        "theta0": [0, 0],
        "theta": [1, -1],
        "N": 2,
        "alpha": 1,
        "phis": [cyc[k % 3] for k in range(K)],
        "betas": betas,
    }


def vrf_errors(pr: Any) -> tuple[list[Any], list[Any]]:
    """theta~_k = theta_k - theta of (4.11)-(4.13) on y_k = phi_k theta, and P_0..P_K."""
    th, P = pr.theta0, pr.P0
    errs, Ps = [th - pr.theta], [P]
    for k in range(pr.K):
        th, P = vrf_step(th, P, pr.phis[k], pr.ys[k], pr.betas[k])
        errs.append(th - pr.theta)
        Ps.append(P)
    return errs, Ps


def M_sum(pr: Any, rho: list[Any], k: int) -> flint.fmpq_mat:
    """M_k = sum_{i=0}^k rho_i phi_i^T phi_i (Theorem 6's notation; zero for k = -1)."""
    M = flint.fmpq_mat(pr.n, pr.n)
    for i in range(k + 1):
        M = M + outer(pr.phis[i]) * rho[i]
    return M
