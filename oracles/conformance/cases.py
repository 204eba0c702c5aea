"""Test cases for checking implementations: inputs, their exact JSON form, and the certified reference.

A :class:`Case` is one run of one algorithm: ``theta_0``, ``P_0``, the data ``(phi_k, y_k)`` and
the algorithm's parameters, all float64 (what a candidate receives).  The same case is what
:func:`oracles.check` generates and shrinks, what ``ltf conform vectors`` writes and what a
failure report replays.

Parameters per algorithm (passed to a candidate factory as keywords, thesis names)
------------------------------------------------------------------------------------
========  =====================================================================================
rls       (none)
crf       ``lam`` (float)
vrf       ``beta``: per-step rates, shape (K,); or a forgetting law of :mod:`estimators.forgetting`
efra      ``alpha, gamma, beta, delta`` (floats)
mrls      ``alpha, gamma, beta, delta`` (floats), ``eps, eta`` (float or (K,))
matrix    ``B``: per-step forgetting matrices (K, n, n), or a rule ``estimators.matrix.VDF`` /
          ``VRDF``; ``Q`` (optional): per-step weights (K, p, p)
sgd       ``mu``: float, (K,) or ``estimators.sgd.InverseLambdaMax``; ``window``: int or (K,)
          ints; ``weights`` (optional): one (p, p) matrix
========  =====================================================================================

JSON (schema ``ltf-case/1``)
----------------------------
Every number is a string holding the *exact* decimal value of the float64 the candidate gets
(``"0.1000000000000000055511151231257827021181583404541015625"`` for ``0.1``), read back with
:func:`oracles.numerics.backends.parse_exact` (no eval) and rounded to the nearest float64, which gives the
same float.  Laws and rules are objects: ``{"law": "saturated-residual", "eta", "gamma"}``,
``{"law": "windowed-residual", "eta", "gamma", "tau", "threshold"}``, ``{"law": "residual-power",
"eta", "alpha"}``, ``{"rule": "vdf", "lam", "eps"}``, ``{"rule": "vrdf", "beta", "eps"}`` (``beta``
a number or a law), ``{"rule": "inverse-lambda-max", "c"}``.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from typing import Any

import numpy as np

from estimators import forgetting as FL
from estimators import matrix as FM
from estimators import sgd as FS
from oracles.conformance import agreement as A
from oracles.files import CaseFormatError
from oracles.numerics import reference as R
from oracles.numerics.backends import (
    ArbBackend,
    ExactBackend,
    PrecisionNotReached,
    SingularError,
    UndecidableError,
    parse_exact,
)

__all__ = [
    "Case",
    "ALGORITHMS",
    "CaseFormatError",
    "case_to_json",
    "case_from_json",
    "exact_decimal",
    "read_number",
    "ReferenceRun",
    "solve_reference",
    "step_data",
    "feasible",
    "needs_replay",
]

ALGORITHMS = A.ALGORITHMS
SCHEMA = "ltf-case/1"


# -- the case -------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Case:
    """One run: initial state, data and parameters (float64), with the labels of the strategies
    that produced it.

    Attributes
    ----------
    algorithm : str
    theta0 : ndarray (n,)
    P0 : ndarray (n, n) or None (SGD)
    phis : ndarray (K, p, n)
    ys : ndarray (K, p)
    params : dict
        See the module docstring.
    labels : tuple of str
        Kinds drawn (``"pe"``, ``"kappa~1e+12"``, ``"lam~0"``, ``"long"``, ``"infeasible"``, ...).
    """

    algorithm: str
    theta0: np.ndarray
    P0: np.ndarray | None
    phis: np.ndarray
    ys: np.ndarray
    params: dict[str, Any] = field(default_factory=dict)
    labels: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        return int(self.theta0.shape[0])

    @property
    def p(self) -> int:
        return int(self.phis.shape[1])

    @property
    def steps(self) -> int:
        return int(self.phis.shape[0])

    @property
    def key(self) -> str:
        """A digest of the exact inputs (equal cases have equal keys)."""
        return hashlib.sha256(json.dumps(case_to_json(self), sort_keys=True).encode()).hexdigest()[:16]

    def factory_call(self) -> tuple[tuple[Any, ...], dict[str, Any]]:
        """Positional and keyword arguments for ``factory(theta0, P0, **params)`` (copies)."""
        args: tuple[Any, ...] = (self.theta0.copy(),) if self.P0 is None else (self.theta0.copy(), self.P0.copy())
        kw = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in self.params.items() if v is not None}
        return args, kw

    def describe(self) -> str:
        lab = ", ".join(self.labels)
        return f"{self.algorithm}: n={self.n}, p={self.p}, K={self.steps}" + (f" [{lab}]" if lab else "")

    def truncated(self, steps: int) -> Case:
        """The first ``steps`` measurements (per-step parameters cut to match)."""
        K = int(steps)
        prm = {}
        for k, v in self.params.items():
            if isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[0] == self.steps and k not in ("weights",):
                prm[k] = v[:K].copy()
            else:
                prm[k] = v
        return Case(self.algorithm, self.theta0, self.P0, self.phis[:K], self.ys[:K], prm, self.labels)


def needs_replay(case: Case) -> str | None:
    """The extra the reference replays from the candidate: ``"beta"`` (a forgetting law),
    ``"B"`` (a VDF/VRDF rule), or ``None``."""
    if case.algorithm == "vrf" and isinstance(case.params.get("beta"), FL.ForgettingLaw):
        return "beta"
    if case.algorithm == "matrix" and isinstance(case.params.get("B"), FM.ForgettingMatrix):
        return "B"
    return None


# -- exact decimals ---------------------------------------------------------------------------------
def exact_decimal(x: float) -> str:
    """The exact decimal value of a float64, as a string (finite numbers only)."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"not a finite number: {x!r}")
    if x == int(x) and abs(x) < 2**63:
        return str(int(x)) if x != 0 or math.copysign(1.0, x) > 0 else "-0"
    d = Decimal(x)
    s = format(d, "f") if -30 <= d.adjusted() <= 30 else str(d)
    return s


def read_number(v: Any, path: str) -> float:
    """A float64 from a JSON value: a decimal/rational string (exact, then rounded to nearest) or
    an integer.  Floats parsed by ``json`` are refused (they would have been rounded once
    already): numbers in case files are strings."""
    if isinstance(v, bool) or v is None:
        raise CaseFormatError(path, f"expected a number as a decimal string, found {v!r}")
    if isinstance(v, int):
        return float(v)
    if not isinstance(v, str):
        raise CaseFormatError(path, f"expected a number as a decimal string, found {type(v).__name__}")
    if len(v) > 2000:
        raise CaseFormatError(path, "number string longer than 2000 characters")
    if v.strip() in ("-0", "-0.0"):
        return -0.0
    try:
        q = parse_exact(v)
    except ValueError as exc:
        raise CaseFormatError(path, str(exc)) from None
    f = _round_fraction(q)
    if not math.isfinite(f):
        raise CaseFormatError(path, f"number out of the float64 range: {v[:40]!r}")
    return f


def _round_fraction(q: Fraction) -> float:
    try:
        return float(q)
    except OverflowError:
        return math.inf if q > 0 else -math.inf


def _nums(a: Any) -> Any:
    a = np.asarray(a, dtype=float)
    if a.ndim == 0:
        return exact_decimal(float(a))
    return [_nums(x) for x in a]


def _law_json(law: Any) -> dict[str, Any]:
    if isinstance(law, FL.SaturatedResidual):
        return {"law": "saturated-residual", "eta": exact_decimal(law.eta), "gamma": exact_decimal(law.gamma)}
    if isinstance(law, FL.WindowedResidual):
        return {
            "law": "windowed-residual",
            "eta": exact_decimal(law.eta),
            "gamma": exact_decimal(law.gamma),
            "tau": int(law.tau),
            "threshold": exact_decimal(law.threshold),
        }
    if isinstance(law, FL.ResidualPower):
        return {"law": "residual-power", "eta": exact_decimal(law.eta), "alpha": exact_decimal(law.alpha)}
    raise TypeError(f"no JSON form for the law {type(law).__name__}")


def _param_json(name: str, v: Any) -> Any:
    if v is None:
        return None
    if isinstance(v, FL.ForgettingLaw):
        return _law_json(v)
    if isinstance(v, FM.VDF):
        return {"rule": "vdf", "lam": exact_decimal(v.lam), "eps": exact_decimal(v.eps)}
    if isinstance(v, FM.VRDF):
        beta = _law_json(v.beta) if isinstance(v.beta, FL.ForgettingLaw) else exact_decimal(float(v.beta))
        return {"rule": "vrdf", "beta": beta, "eps": exact_decimal(v.eps)}
    if isinstance(v, FS.InverseLambdaMax):
        return {"rule": "inverse-lambda-max", "c": exact_decimal(v.c)}
    if name == "window":
        a = np.asarray(v)
        return int(a) if a.ndim == 0 else [int(x) for x in a]
    if isinstance(v, str):
        return v
    return _nums(v)


def case_to_json(case: Case) -> dict[str, Any]:
    """The ``ltf-case/1`` JSON object of a case (exact decimal strings)."""
    inputs: dict[str, Any] = {"theta0": _nums(case.theta0)}
    if case.P0 is not None:
        inputs["P0"] = _nums(case.P0)
    inputs["phis"] = _nums(case.phis)
    inputs["ys"] = _nums(case.ys)
    inputs["params"] = {k: _param_json(k, v) for k, v in case.params.items()}
    return {
        "schema": SCHEMA,
        "algorithm": case.algorithm,
        "shape": {"n": case.n, "p": case.p, "K": case.steps},
        "labels": list(case.labels),
        "inputs": inputs,
    }


# -- reading (untrusted input) -------------------------------------------------------------------
MAX_STEPS = 100_000
MAX_N = 64
MAX_P = 64


def _obj(v: Any, path: str, keys: set[str], required: set[str]) -> dict[str, Any]:
    if not isinstance(v, dict):
        raise CaseFormatError(path, f"expected an object, found {type(v).__name__}")
    extra = set(v) - keys
    if extra:
        raise CaseFormatError(path, f"unknown keys {sorted(extra)}")
    missing = required - set(v)
    if missing:
        raise CaseFormatError(path, f"missing keys {sorted(missing)}")
    return v


def _array(v: Any, path: str, shape: tuple[int, ...]) -> np.ndarray:
    """A float64 array of exactly ``shape`` from nested lists of decimal strings."""
    if len(shape) == 0:
        return np.asarray(read_number(v, path))
    if not isinstance(v, list) or len(v) != shape[0]:
        n = len(v) if isinstance(v, list) else type(v).__name__
        raise CaseFormatError(path, f"expected a list of {shape[0]} entries, found {n}")
    out = np.empty(shape)
    for i, x in enumerate(v):
        out[i] = _array(x, f"{path}[{i}]", shape[1:])
    return out


def _int(v: Any, path: str, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise CaseFormatError(path, f"expected an integer in [{lo}, {hi}], found {v!r}")
    return v


def _law_from(v: Any, path: str) -> Any:
    kind = v.get("law") if isinstance(v, dict) else None
    if kind == "saturated-residual":
        o = _obj(v, path, {"law", "eta", "gamma"}, {"law", "eta", "gamma"})
        return FL.SaturatedResidual(read_number(o["eta"], path + ".eta"), read_number(o["gamma"], path + ".gamma"))
    if kind == "windowed-residual":
        o = _obj(v, path, {"law", "eta", "gamma", "tau", "threshold"}, {"law", "eta", "gamma", "tau"})
        return FL.WindowedResidual(
            read_number(o["eta"], path + ".eta"),
            read_number(o["gamma"], path + ".gamma"),
            _int(o["tau"], path + ".tau", 1, 10_000),
            read_number(o.get("threshold", "1"), path + ".threshold"),
        )
    if kind == "residual-power":
        o = _obj(v, path, {"law", "eta", "alpha"}, {"law", "eta", "alpha"})
        return FL.ResidualPower(read_number(o["eta"], path + ".eta"), read_number(o["alpha"], path + ".alpha"))
    raise CaseFormatError(path, f"unknown forgetting law {kind!r}")


def _params_from(alg: str, v: Any, path: str, n: int, p: int, K: int) -> dict[str, Any]:
    try:
        return _params_from_checked(alg, v, path, n, p, K)
    except CaseFormatError:
        raise
    except ValueError as exc:  # a parameter out of its range (typed errors of the estimators)
        raise CaseFormatError(path, str(exc)) from None


def _params_from_checked(alg: str, v: Any, path: str, n: int, p: int, K: int) -> dict[str, Any]:
    scal = lambda o, k: read_number(o[k], f"{path}.{k}")  # noqa: E731
    if alg == "rls":
        _obj(v, path, set(), set())
        return {}
    if alg == "crf":
        o = _obj(v, path, {"lam"}, {"lam"})
        return {"lam": scal(o, "lam")}
    if alg == "vrf":
        o = _obj(v, path, {"beta"}, {"beta"})
        b = o["beta"]
        return {"beta": _law_from(b, path + ".beta") if isinstance(b, dict) else _array(b, path + ".beta", (K,))}
    if alg in ("efra", "mrls"):
        keys = {"alpha", "gamma", "beta", "delta"} | ({"eps", "eta"} if alg == "mrls" else set())
        o = _obj(v, path, keys, {"alpha", "gamma", "beta", "delta"})
        out: dict[str, Any] = {k: scal(o, k) for k in ("alpha", "gamma", "beta", "delta")}
        for k in ("eps", "eta"):
            if k in o:
                out[k] = _array(o[k], f"{path}.{k}", (K,)) if isinstance(o[k], list) else scal(o, k)
        return out
    if alg == "matrix":
        o = _obj(v, path, {"B", "Q"}, {"B"})
        B = o["B"]
        if isinstance(B, dict):
            kind = B.get("rule")
            if kind == "vdf":
                r = _obj(B, path + ".B", {"rule", "lam", "eps"}, {"rule", "lam", "eps"})
                Bv: Any = FM.VDF(read_number(r["lam"], path + ".B.lam"), eps=read_number(r["eps"], path + ".B.eps"))
            elif kind == "vrdf":
                r = _obj(B, path + ".B", {"rule", "beta", "eps"}, {"rule", "beta", "eps"})
                beta = (
                    _law_from(r["beta"], path + ".B.beta")
                    if isinstance(r["beta"], dict)
                    else read_number(r["beta"], path + ".B.beta")
                )
                Bv = FM.VRDF(beta, eps=read_number(r["eps"], path + ".B.eps"))
            else:
                raise CaseFormatError(path + ".B", f"unknown rule {kind!r}")
        else:
            Bv = _array(B, path + ".B", (K, n, n))
        Q = o.get("Q")
        return {"B": Bv, "Q": None if Q is None else _array(Q, path + ".Q", (K, p, p))}
    if alg == "sgd":
        o = _obj(v, path, {"mu", "window", "weights"}, {"mu"})
        mu = o["mu"]
        if isinstance(mu, dict):
            r = _obj(mu, path + ".mu", {"rule", "c"}, {"rule", "c"})
            if r["rule"] != "inverse-lambda-max":
                raise CaseFormatError(path + ".mu", f"unknown rule {r['rule']!r}")
            muv: Any = FS.InverseLambdaMax(read_number(r["c"], path + ".mu.c"))
        elif isinstance(mu, list):
            muv = _array(mu, path + ".mu", (K,))
        else:
            muv = read_number(mu, path + ".mu")
        w = o.get("window", 0)
        if isinstance(w, list):
            if len(w) != K:
                raise CaseFormatError(path + ".window", f"expected {K} integers")
            wv: Any = np.array([_int(x, f"{path}.window[{i}]", 0, i) for i, x in enumerate(w)])
        else:
            wv = _int(w, path + ".window", 0, MAX_STEPS)
        W = o.get("weights")
        return {"mu": muv, "window": wv, "weights": None if W is None else _array(W, path + ".weights", (p, p))}
    raise CaseFormatError(path, f"unknown algorithm {alg!r}")


def case_from_json(obj: Any, path: str = "case") -> Case:
    """A :class:`Case` from a parsed ``ltf-case/1`` object (validated; raises :class:`CaseFormatError`)."""
    o = _obj(
        obj,
        path,
        {"schema", "algorithm", "shape", "labels", "inputs", "expected", "id", "note", "failure", "generator"},
        {"schema", "algorithm", "shape", "inputs"},
    )
    if o["schema"] != SCHEMA:
        raise CaseFormatError(path + ".schema", f"expected {SCHEMA!r}, found {o['schema']!r}")
    alg = o["algorithm"]
    if alg not in ALGORITHMS:
        raise CaseFormatError(path + ".algorithm", f"expected one of {list(ALGORITHMS)}, found {alg!r}")
    sh = _obj(o["shape"], path + ".shape", {"n", "p", "K"}, {"n", "p", "K"})
    n = _int(sh["n"], path + ".shape.n", 1, MAX_N)
    p = _int(sh["p"], path + ".shape.p", 1, MAX_P)
    K = _int(sh["K"], path + ".shape.K", 0, MAX_STEPS)
    inp = _obj(o["inputs"], path + ".inputs", {"theta0", "P0", "phis", "ys", "params"}, {"theta0", "phis", "ys"})
    theta0 = _array(inp["theta0"], path + ".inputs.theta0", (n,))
    P0 = None
    if alg != "sgd":
        if "P0" not in inp:
            raise CaseFormatError(path + ".inputs", "missing P0")
        P0 = _array(inp["P0"], path + ".inputs.P0", (n, n))
    phis = _array(inp["phis"], path + ".inputs.phis", (K, p, n))
    ys = _array(inp["ys"], path + ".inputs.ys", (K, p))
    params = _params_from(alg, inp.get("params", {}), path + ".inputs.params", n, p, K)
    labels = o.get("labels", [])
    if not isinstance(labels, list) or not all(isinstance(x, str) and len(x) < 200 for x in labels):
        raise CaseFormatError(path + ".labels", "expected a list of short strings")
    return Case(alg, theta0, P0, phis, ys, params, tuple(labels))


# -- feasibility (EFRA, MRLS) ----------------------------------------------------------------------
def feasible(case: Case) -> tuple[bool, bool, list[str]]:
    """``(feasible, near_boundary, violated)`` for EFRA/MRLS cases (``(True, False, [])`` otherwise).

    Decided by the reference in Arb on the exact inputs.  ``near_boundary``: the decision changes
    when some parameter is perturbed by 8 units in its last place (a float implementation deciding
    the hypotheses in floating point may then legitimately decide otherwise).
    """
    if case.algorithm not in ("efra", "mrls"):
        return True, False, []
    mod = R.efra if case.algorithm == "efra" else R.mrls
    names = ("alpha", "gamma", "beta", "delta")
    vals = [float(case.params[k]) for k in names]

    def decide(vs: list[float]) -> list[str] | None:
        try:
            return mod.feasibility(*vs, P0=case.P0)
        except (UndecidableError, SingularError, ArithmeticError, ValueError):
            return None

    bad = decide(vals)
    if bad is None:
        return False, True, ["undecidable"]
    near = False
    for i in range(4):
        for s in (-8, 8):
            vs = list(vals)
            vs[i] = float(np.nextafter(vs[i], math.copysign(math.inf, s)))
            for _ in range(abs(s) - 1):
                vs[i] = float(np.nextafter(vs[i], math.copysign(math.inf, s)))
            other = decide(vs)
            if other is None or (not other) != (not bad):
                near = True
                break
        if near:
            break
    if not near and case.P0 is not None:  # (3.8)/(3.16) on P0: a perturbation of P0 by 8 ulps
        for s in (1 - 16 * A.U64, 1 + 16 * A.U64):
            try:
                other = mod.feasibility(*vals, P0=case.P0 * s)
            except (UndecidableError, SingularError, ArithmeticError, ValueError):
                other = None
            if other is None or (not other) != (not bad):
                near = True
                break
    return not bad, near, list(bad)


# -- the reference ------------------------------------------------------------------------------
def _reference(case: Case, backend: Any, replay: dict[str, np.ndarray] | None) -> Any:
    th, P0, prm = case.theta0, case.P0, case.params
    alg = case.algorithm
    if alg == "rls":
        return R.RLS(th, P0, backend=backend)
    if alg == "crf":
        return R.CRF(th, P0, prm["lam"], backend=backend)
    if alg == "vrf":
        beta = prm["beta"]
        if isinstance(beta, FL.ForgettingLaw):
            if replay is not None and "beta" in replay:
                beta = np.asarray(replay["beta"], dtype=float)
        return R.VRF(th, P0, beta, backend=backend)
    if alg == "efra":
        return R.EFRA(
            th,
            P0,
            alpha=prm["alpha"],
            gamma=prm["gamma"],
            beta=prm["beta"],
            delta=prm["delta"],
            check_feasible=False,
            backend=backend,
        )
    if alg == "mrls":
        return R.MRLS(
            th,
            P0,
            alpha=prm["alpha"],
            gamma=prm["gamma"],
            beta=prm["beta"],
            delta=prm["delta"],
            eps=prm.get("eps", 1.0),
            eta=prm.get("eta", 1.0),
            check_feasible=False,
            backend=backend,
        )
    if alg == "matrix":
        B = prm["B"]
        if isinstance(B, FM.ForgettingMatrix) and replay is not None and "B" in replay:
            B = np.asarray(replay["B"], dtype=float)
        return R.MatrixForgetting(th, P0, B=B, Q=prm.get("Q"), backend=backend)
    if alg == "sgd":
        return R.SGD(th, prm["mu"], window=prm.get("window", 0), weights=prm.get("weights"), backend=backend)
    raise ValueError(f"algorithm: expected one of {ALGORITHMS}, found {alg!r}")


_EXTRAS = {
    "matrix": ("rank_R", "Pi", "gamma", "R", "B"),
    "sgd": ("mu", "window"),
    "vrf": ("beta",),
}


def step_data(case: Case, ref: A.ExactTrajectory, replay: dict[str, np.ndarray] | None = None) -> A.StepData:
    """The per-step inputs of the tolerance model for a case and its reference."""
    alg = case.algorithm
    K, n = ref.steps, case.n
    phis, ys = case.phis[:K], case.ys[:K]
    prm = case.params
    I = np.eye(n)
    if alg == "rls":
        return A.StepData(alg, phis, ys, B=np.broadcast_to(I, (K, n, n)))
    if alg == "crf":
        return A.StepData(alg, phis, ys, B=np.broadcast_to(I / math.sqrt(prm["lam"]), (K, n, n)))
    if alg == "vrf":
        beta = ref.extras.get("beta")
        if beta is None and replay is not None and "beta" in replay:
            beta = replay["beta"]
        if beta is None:
            beta = np.zeros(0) if isinstance(prm["beta"], FL.ForgettingLaw) else np.asarray(prm["beta"], dtype=float)
        beta = np.asarray(beta, dtype=float).reshape(-1)[:K]
        return A.StepData(alg, phis, ys, B=np.sqrt(beta)[:, None, None] * I[None])
    if alg == "efra":
        return A.StepData(alg, phis, ys, params={k: prm[k] for k in ("alpha", "gamma", "beta", "delta")})
    if alg == "mrls":
        out = {k: prm[k] for k in ("alpha", "gamma", "beta", "delta")}
        for k in ("eps", "eta"):
            out[k] = np.broadcast_to(np.asarray(prm.get(k, 1.0), dtype=float), (case.steps,))[:K]
        return A.StepData(alg, phis, ys, params=out)
    if alg == "matrix":
        B = prm["B"]
        if isinstance(B, FM.ForgettingMatrix):
            B = replay["B"] if replay is not None and "B" in replay else ref.extras.get("B", np.zeros((0, n, n)))
        B = np.asarray(B, dtype=float)[:K]
        scalar = bool(np.all(B == B[:, :1, :1] * I[None])) if K else True
        Q = prm.get("Q")
        Qinv = None if Q is None else np.linalg.inv(np.asarray(Q, dtype=float)[:K])
        t7 = None
        if "rank_R" in ref.extras:
            rank = np.asarray(ref.extras["rank_R"], dtype=int)[:K]
            Pi = ref.extras["Pi"][:K]
            gam = ref.extras["gamma"][:K]
            Rm = ref.extras["R"][:K]
            r_prev = np.empty((K, n))
            if K:
                th0 = ref.theta[0] + ref.theta_lo[0]
                r_prev[0] = np.linalg.solve(ref.P[0], th0)  # type: ignore[index]
                r = np.einsum("kab,kb->ka", Pi, gam)
                r_prev[1:] = r[:-1]
            with np.errstate(all="ignore"):
                ev = np.sort(np.abs(np.linalg.eigvalsh(0.5 * (Rm + np.swapaxes(Rm, -1, -2)))), axis=-1)
            gap = np.array([ev[k, n - rank[k]] if rank[k] > 0 else np.inf for k in range(K)])
            t7 = {"rank": rank, "Pi": Pi, "gamma": gam, "R": Rm, "r_prev": r_prev, "gap": gap, "abs_eig": ev}
        return A.StepData(alg, phis, ys, B=B, scalar_B=scalar, Qinv=Qinv, theorem7=t7)
    if alg == "sgd":
        mu = ref.extras.get("mu")
        if mu is None:
            mu = np.broadcast_to(np.asarray(prm["mu"], dtype=float), (case.steps,))
        window = ref.extras.get("window")
        if window is None:
            w = prm.get("window", 0)
            window = np.minimum(np.arange(case.steps), w) if np.ndim(w) == 0 else np.asarray(w)
        W = prm.get("weights")
        return A.StepData(
            alg,
            phis,
            ys,
            params={
                "mu": np.asarray(mu, dtype=float)[:K],
                "window": np.asarray(window, dtype=int)[:K],
                "W": None if W is None else np.asarray(W, dtype=float),
                "mu_rule": isinstance(prm["mu"], FS.InverseLambdaMax),
            },
        )
    raise ValueError(f"algorithm: expected one of {ALGORITHMS}, found {alg!r}")


@dataclass
class ReferenceRun:
    """A certified reference trajectory with its tolerance prediction.

    Attributes
    ----------
    status : str
        ``"ok"``, or ``"undecidable"`` (a comparison or rank the backends could not decide),
        ``"error"`` (the reference itself failed, e.g. a singular innovation in exact arithmetic).
    exact : ExactTrajectory or None
    data : StepData or None
    prediction : Prediction or None
    backend, prec : str, int or None
    note : str
    stopped_at : int or None
        When the reference could not decide a later step: the states ``0..stopped_at`` it decided.
    """

    status: str
    exact: A.ExactTrajectory | None = None
    data: A.StepData | None = None
    prediction: A.Prediction | None = None
    backend: str = ""
    prec: int | None = None
    note: str = ""
    raw: Any = None
    stopped_at: int | None = None


def _rel_rad(ex: A.ExactTrajectory) -> float:
    with np.errstate(all="ignore"):
        t = ex.theta_rad / np.maximum(np.linalg.norm(ex.theta, axis=-1), np.finfo(float).tiny)
        r = float(np.max(np.where(ex.theta_rad == 0, 0.0, t)))
        if ex.P is not None and ex.P_rad is not None:
            s = np.sqrt(np.sum(ex.P * ex.P, axis=(-2, -1)))
            q = ex.P_rad / np.maximum(s, np.finfo(float).tiny)
            r = max(r, float(np.max(np.where(ex.P_rad == 0, 0.0, q))))
    return r if math.isfinite(r) else math.inf


def _run_prefix(ref: Any, phis: np.ndarray, ys: np.ndarray) -> tuple[Any, BaseException | None]:
    """:func:`oracles.numerics.reference.run`, keeping the steps done before an undecidable comparison."""
    from oracles.numerics.reference.trajectory import RefTrajectory, _native_data

    b = ref.backend
    thetas = [ref.theta_matrix]
    Ps = [ref.P_matrix] if ref.has_P else None
    extras: dict[str, list] = {}
    err: BaseException | None = None
    with b.scope():
        for phi_m, y_m in _native_data(ref, phis, ys):
            try:
                ex = ref._advance(phi_m, y_m)
            except (UndecidableError, SingularError, PrecisionNotReached) as exc:
                err = exc
                break
            thetas.append(ref.theta_matrix)
            if Ps is not None:
                Ps.append(ref.P_matrix)
            for key, v in ex.items():
                extras.setdefault(key, []).append(v)
    return RefTrajectory(b, thetas, Ps, extras, 0), err


def solve_reference(
    case: Case,
    u: float,
    *,
    replay: dict[str, np.ndarray] | None = None,
    start_prec: int = 128,
    max_prec: int = 4096,
    exact_limit: int = 80,
) -> ReferenceRun:
    """Run the reference in Arb at increasing precision until its radius is below 1 % of the
    predicted tolerance at every verifiable step (see :mod:`oracles.conformance.agreement`).

    An undecidable comparison (the rank of ``R_k``, a law's threshold) or a ball matrix that is not
    certifiably nonsingular raises the precision; a small case (``K * n^2 <= exact_limit``) whose
    comparison stays undecidable at 1024 bits is run in exact rationals (an exactly singular
    ``R_k`` is never decided by balls).  Otherwise the steps decided before the undecidable one are
    returned (``stopped_at``, with the reason in ``note``).
    """
    extras = _EXTRAS.get(case.algorithm, ())
    prec = int(start_prec)
    pred: A.Prediction | None = None
    data: A.StepData | None = None
    last_reason = ""
    best: tuple[Any, int] | None = None  # the longest decided prefix: (trajectory, precision)
    small = case.steps * case.n * case.n <= exact_limit
    while True:
        b = ArbBackend(prec=prec)
        traj, err = _run_prefix(_reference(case, b, replay), case.phis, case.ys)
        if err is not None:
            last_reason = f"step {traj.steps}: {type(err).__name__}: {err}"
            if best is None or traj.steps > best[0].steps:
                best = (traj, prec)
            if prec >= max_prec or (small and isinstance(err, UndecidableError) and prec >= 1024):
                break
            prec = min(2 * prec, max_prec)
            continue
        ex = A.exact_trajectory(traj, extras)
        rel = _rel_rad(ex)
        if rel > 1e-20 and prec < max_prec:
            need = prec + int(math.ceil(math.log2(max(rel, 1e-300)) + 80)) + 16 if math.isfinite(rel) else 2 * prec
            prec = min(max(need, prec + 64), max_prec)
            continue
        if pred is None or data is None:
            data = step_data(case, ex, replay)
            pred = A.predict(data, ex, u)
        cert = pred.certified(ex)
        if cert.reason_uncertified and prec < max_prec:
            prec = min(max(prec + cert.bits_needed, prec + 64), max_prec)
            continue
        return ReferenceRun("ok", ex, data, cert, "arb", prec, "", traj)
    if small:
        try:
            traj = R.run(_reference(case, ExactBackend(), replay), case.phis, case.ys)
            ex = A.exact_trajectory(traj, extras)
            data = step_data(case, ex, replay)
            pred = A.predict(data, ex, u).certified(ex)
            return ReferenceRun("ok", ex, data, pred, "exact", None, f"Arb: {last_reason}; exact rationals used", traj)
        except (ZeroDivisionError, SingularError, ArithmeticError) as exc:
            last_reason += f"; exact rationals: {type(exc).__name__}: {exc}"
    if best is not None and best[0].steps >= 1:
        traj, bp = best
        ex = A.exact_trajectory(traj, extras)
        sub = case.truncated(traj.steps)
        rep = None if replay is None else {k: v[: traj.steps] for k, v in replay.items()}
        data = step_data(sub, ex, rep)
        pred = A.predict(data, ex, u).certified(ex)
        return ReferenceRun(
            "ok", ex, data, pred, "arb", bp, f"undecidable after step {traj.steps}: {last_reason}", traj, traj.steps
        )
    return ReferenceRun("undecidable", note=last_reason or "precision cap reached")
