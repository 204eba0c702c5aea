"""Language-agnostic conformance: test vectors and trace checking with files (``ltf conform``).

An implementer in any language runs the cases of a vector directory and writes one *trace* per
case; ``ltf conform check`` decides each trace against the certified reference with the
tolerance model of :mod:`oracles.conformance.agreement` for the precision the trace declares, and exits
with status 0 (every trace passes), 1 (some trace fails) or 2 (bad files or usage).

    ltf conform vectors --algorithm crf --count 50 --seed 1 --out vectors/crf
    my-implementation vectors/crf/*.json            # writes traces/crf-0001.json, ...
    ltf conform check traces/*.json --vectors vectors/crf

File formats (all UTF-8 JSON, parsed by a strict grammar: no NaN/Infinity, no duplicate keys,
size limits; numbers read by :func:`oracles.numerics.backends.parse_exact`, never ``eval``)
------------------------------------------------------------------------------------------------
* case ``<id>.json`` (schema ``ltf-case/1``, see :mod:`oracles.conformance.cases`): ``id``, ``algorithm``,
  ``shape {n, p, K}``, ``labels``, ``inputs {theta0, P0, phis, ys, params}`` with every number an
  exact decimal string of a float64, and ``expected``: ``precision`` (the format the tolerances
  are for), ``theta`` (K+1 vectors) and ``P`` (K+1 matrices) of the reference as 25-digit
  decimals, ``tol_theta`` / ``tol_P`` (bounds on ``||theta_k - theta_ref,k||_2`` and
  ``||P_k - P_ref,k||_F``), ``checked`` (states covered by the model), ``reference`` (backend,
  bits).  For law/rule cases the expected trajectory is the reference's own (the checker replays
  the trace's ``beta``/``B`` instead).
* ``index.json`` (schema ``ltf-vectors/1``): the cases with their algorithm, labels and SHA-256.
* trace (schema ``ltf-trace/1``): ``case`` (the case id), optional ``case_sha256``,
  ``implementation`` (free text), ``precision`` (``"binary64"``, ``"binary32"``, ...),
  ``theta`` (``K'+1`` vectors: ``theta_0`` and the state after each update), ``P`` (``K'+1``
  matrices; not for SGD), optional ``extras`` (per update: ``beta``, ``B``, ``rank_R``, ``Pi``,
  ``residual``, ``mu``) and optional ``error`` (``{"step": k, "message": ...}`` when the
  implementation stopped at update ``k``).  Numbers may be JSON numbers or decimal strings; each
  is rounded to the declared precision, so print with round-trip precision (17 significant
  digits for binary64, 9 for binary32).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
import warnings
from decimal import Context, Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from estimators.errors import InputError
from oracles.conformance import agreement as A
from oracles.conformance import case_strategies as S
from oracles.conformance.campaign import check
from oracles.conformance.cases import (
    ALGORITHMS,
    Case,
    CaseFormatError,
    case_from_json,
    case_to_json,
    needs_replay,
    solve_reference,
)
from oracles.conformance.causes import diagnose
from oracles.conformance.profiles import P0_KINDS, THETA0_KINDS, Profile
from oracles.conformance.trace import VERDICTS, Outcome, Trace, decide
from oracles.files import MAX_BYTES, MAX_NUMBER_CHARS, read_json
from oracles.generation import reproducible_generation
from oracles.numerics.backends import parse_exact

__all__ = [
    "add_arguments",
    "main",
    "load_factory",
    "write_vectors",
    "read_trace",
    "write_trace",
    "check_trace",
    "TRACE_SCHEMA",
]

TRACE_SCHEMA = "ltf-trace/1"
INDEX_SCHEMA = "ltf-vectors/1"


def _decimal(q: Fraction, digits: int = 25) -> str:
    ctx = Context(prec=digits)
    return str(ctx.divide(Decimal(q.numerator), Decimal(q.denominator)))


def _dd(hi: np.ndarray, lo: np.ndarray) -> Any:
    if hi.ndim == 0:
        return _decimal(Fraction(float(hi)) + Fraction(float(lo)))
    return [_dd(h, lo_) for h, lo_ in zip(hi, lo)]


def _floats(a: np.ndarray) -> list[Any]:
    return [repr(float(x)) for x in np.asarray(a, dtype=float).reshape(-1)]


# -- vectors ---------------------------------------------------------------------------------------
def write_vectors(
    algorithm: str,
    out: Path,
    *,
    count: int = 20,
    seed: int = 0,
    precision: str = "binary64",
    length: tuple[int, int] = (1, 60),
    long_horizon: int = 0,
    laws: bool = True,
    rules: bool = True,
    profile: Profile | None = None,
    log: Any = None,
) -> list[Path]:
    """Draw ``count`` distinct cases with :func:`oracles.conformance.case_strategies.cases` (seeded, inside
    ``profile``), compute their certified reference and tolerances for ``precision``, and write
    ``<out>/<algorithm>-NNNN.json`` and ``<out>/index.json``.  Cases whose reference is
    undecidable are skipped (and reported)."""
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as hseed

    u = A.PRECISIONS[precision]
    profile = profile or Profile()
    out.mkdir(parents=True, exist_ok=True)
    drawn: dict[str, Case] = {}

    @settings(
        max_examples=3 * int(count),
        database=None,
        deadline=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @hseed(int(seed))
    @given(
        S.cases(
            algorithm,
            n=profile.n,
            p=profile.p,
            length=length,
            long_horizon=long_horizon,
            laws=laws,
            rules=rules,
            profile=profile,
        )
    )
    def collect(case: Case) -> None:
        if len(drawn) < int(count):
            drawn.setdefault(case.key, case)  # hypothesis repeats simple cases: keep each once

    with reproducible_generation():
        collect()
    written: list[Path] = []
    index = []
    for i, case in enumerate(drawn.values()):
        cid = f"{algorithm}-{i:04d}"
        rr = solve_reference(case, u)
        if rr.status != "ok" or rr.exact is None or rr.prediction is None:
            if log:
                print(f"skipped {cid}: reference {rr.status} ({rr.note[:100]})", file=log)
            continue
        ex, pred = rr.exact, rr.prediction
        obj = case_to_json(case)
        obj["id"] = cid
        exp: dict[str, Any] = {
            "precision": precision,
            "theta": _dd(ex.theta, ex.theta_lo),
            "tol_theta": _floats(pred.tol_theta),
            "checked": int(pred.verifiable_steps),
            "reference": {"backend": rr.backend, "bits": rr.prec},
        }
        if ex.P is not None and pred.tol_P is not None:
            exp["P"] = _dd(ex.P, ex.P_lo)
            exp["tol_P"] = _floats(pred.tol_P)
        if needs_replay(case):
            exp["note"] = "the checker replays the trace's reported " + str(needs_replay(case))
        obj["expected"] = exp
        path = out / f"{cid}.json"
        text = json.dumps(obj, indent=1)
        _write_atomic(path, text)
        written.append(path)
        index.append(
            {
                "id": cid,
                "file": path.name,
                "algorithm": algorithm,
                "labels": list(case.labels),
                "shape": obj["shape"],
                "sha256": hashlib.sha256(text.encode()).hexdigest(),
            }
        )
    meta = {"schema": INDEX_SCHEMA, "algorithm": algorithm, "seed": seed, "precision": precision}
    meta["profile"] = profile.to_json()
    meta["cases"] = index
    _write_atomic(out / "index.json", json.dumps(meta, indent=1))
    return written


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)


# -- traces ------------------------------------------------------------------------------------------
def _round_to(q: Fraction, dtype: Any) -> float:
    """Nearest value of ``dtype`` to ``q`` (correctly rounded, returned as a float64); beyond the
    format's range it rounds to an infinity, as IEEE 754 rounding does (``1e400`` in binary64 is
    ``inf``, judged like any other non-finite state)."""
    try:
        f64 = float(q)
    except OverflowError:
        return math.inf if q > 0 else -math.inf
    if dtype == np.float64 or not math.isfinite(f64):
        return f64
    f = np.asarray(f64, dtype=dtype)
    best = f
    for cand in (np.nextafter(f, dtype(-np.inf)), np.nextafter(f, dtype(np.inf))):
        if math.isfinite(float(cand)) and abs(Fraction(float(cand)) - q) < abs(Fraction(float(best)) - q):
            best = cand
    return float(best)


_DTYPES = {"binary64": np.float64, "binary32": np.float32, "binary16": np.float16}


#: How a trace writes a non-finite number: ``null`` (what ``JSON.stringify`` makes of NaN and
#: Infinity) or one of these strings.
NON_FINITE = {"nan": math.nan, "inf": math.inf, "+inf": math.inf, "-inf": -math.inf}


def _tnum(v: Any, path: str, dtype: Any) -> float:
    if v is None:
        return math.nan
    if isinstance(v, bool):
        raise CaseFormatError(path, f"expected a number, found {v!r}")
    if isinstance(v, int):
        return _round_to(Fraction(v), dtype)
    if not isinstance(v, str) or len(v) > MAX_NUMBER_CHARS:
        raise CaseFormatError(path, f"expected a number, found {type(v).__name__}")
    if v.strip().lower() in NON_FINITE:
        return NON_FINITE[v.strip().lower()]
    try:
        q = parse_exact(v)
    except ValueError as exc:
        raise CaseFormatError(path, str(exc)) from None
    return _round_to(q, dtype)


def _tarray(v: Any, path: str, shape: tuple[int, ...], dtype: Any) -> np.ndarray:
    if not shape:
        return np.asarray(_tnum(v, path, dtype))
    if not isinstance(v, list) or len(v) != shape[0]:
        n = len(v) if isinstance(v, list) else type(v).__name__
        raise CaseFormatError(path, f"expected a list of {shape[0]} entries, found {n}")
    out = np.empty(shape)
    for i, x in enumerate(v):
        out[i] = _tarray(x, f"{path}[{i}]", shape[1:], dtype)
    return out


def read_trace(obj: Any, case: Case, path: str = "trace") -> Any:
    """A :class:`oracles.conformance.trace.Trace` from a parsed ``ltf-trace/1`` object (validated against the
    case's shapes)."""

    if not isinstance(obj, dict):
        raise CaseFormatError(path, "expected an object")
    allowed = {
        "schema",
        "case",
        "case_sha256",
        "implementation",
        "precision",
        "theta",
        "P",
        "extras",
        "error",
        "unsupported",
    }
    extra = set(obj) - allowed
    if extra:
        raise CaseFormatError(path, f"unknown keys {sorted(extra)}")
    if obj.get("schema") != TRACE_SCHEMA:
        raise CaseFormatError(path + ".schema", f"expected {TRACE_SCHEMA!r}, found {obj.get('schema')!r}")
    prec = obj.get("precision", "binary64")
    if prec not in _DTYPES:
        raise CaseFormatError(path + ".precision", f"expected one of {sorted(_DTYPES)}, found {prec!r}")
    dtype = _DTYPES[prec]
    n, K = case.n, case.steps
    if "unsupported" in obj:
        why = obj["unsupported"]
        if not isinstance(why, str) or set(obj) - {"schema", "case", "case_sha256", "implementation", "unsupported"}:
            raise CaseFormatError(path + ".unsupported", "expected a reason (a string) and no states")
        return None
    th = obj.get("theta")
    if not isinstance(th, list) or not 1 <= len(th) <= K + 1:
        raise CaseFormatError(path + ".theta", f"expected a list of 1..{K + 1} states")
    m = len(th)
    theta = _tarray(th, path + ".theta", (m, n), dtype)
    P = None
    if case.P0 is not None:
        if "P" not in obj:
            raise CaseFormatError(path, "missing P")
        P = _tarray(obj["P"], path + ".P", (m, n, n), dtype)
    extras: dict[str, list] = {}
    ex = obj.get("extras", {})
    if not isinstance(ex, dict):
        raise CaseFormatError(path + ".extras", "expected an object")
    shapes = {"beta": (), "mu": (), "rank_R": (), "residual": (case.p,), "B": (n, n), "Pi": (n, n)}
    for key, vals in ex.items():
        if key not in shapes:
            raise CaseFormatError(path + ".extras", f"unknown extra {key!r} (known: {sorted(shapes)})")
        if not isinstance(vals, list) or len(vals) > K:
            raise CaseFormatError(f"{path}.extras.{key}", f"expected a list of at most {K} entries")
        extras[key] = [_tarray(v, f"{path}.extras.{key}[{i}]", shapes[key], np.float64) for i, v in enumerate(vals)]
    err = obj.get("error")
    error = None
    if err is not None:
        if not isinstance(err, dict) or not isinstance(err.get("step"), int) or isinstance(err.get("step"), bool):
            raise CaseFormatError(path + ".error", 'expected {"step": int, "message": str}')
        k = int(err["step"])
        if k != m - 1:
            raise CaseFormatError(path + ".error.step", f"the error step must be the last state index, {m - 1}")
        error = (k, "ReportedError", str(err.get("message", ""))[:500])
    problems = []
    fin = np.all(np.isfinite(theta), axis=-1) & (np.all(np.isfinite(P), axis=(-2, -1)) if P is not None else True)
    if not np.all(fin):
        k = int(np.flatnonzero(~fin)[0])
        problems.append((k, "non-finite", f"state {k} is not finite"))
        theta, P = theta[:k], None if P is None else P[:k]
    u = A.PRECISIONS[prec]
    updates = max(theta.shape[0] - 1, 0)
    if error is None and not problems and theta.shape[0] < K + 1:
        error = (updates, "Truncated", f"the trace stops after {updates} of {K} updates without an error")
    return Trace(theta, P, extras, u, updates, error, None, problems)


def write_trace(
    path: str | Path,
    case_id: str,
    theta: Any,
    P: Any = None,
    *,
    extras: dict[str, Any] | None = None,
    precision: str = "binary64",
    implementation: str = "",
    error: tuple[int, str] | None = None,
) -> Path:
    """Write an ``ltf-trace/1`` file atomically (numbers with round-trip precision; a non-finite
    number as the string ``"nan"``, ``"inf"`` or ``"-inf"``, since JSON has none).  States after
    the first non-finite one are left out."""
    digits = {"binary64": 17, "binary32": 9, "binary16": 5}[precision]
    theta = np.asarray(theta, dtype=float)
    P = None if P is None else np.asarray(P, dtype=float)
    fin = np.all(np.isfinite(theta), axis=-1)
    if P is not None:
        fin &= np.all(np.isfinite(P), axis=(-2, -1))
    if not np.all(fin):
        m = int(np.flatnonzero(~fin)[0]) + 1
        theta, P = theta[:m], None if P is None else P[:m]
        if extras:
            extras = {k: list(v)[: max(m - 1, 0)] for k, v in extras.items()}

    def num(a: Any) -> Any:
        a = np.asarray(a, dtype=float)
        if a.ndim == 0:
            x = float(a)
            if not math.isfinite(x):
                return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
            return float(f"{x:.{digits}g}")
        return [num(x) for x in a]

    obj: dict[str, Any] = {
        "schema": TRACE_SCHEMA,
        "case": case_id,
        "implementation": implementation,
        "precision": precision,
        "theta": num(theta),
    }
    if P is not None:
        obj["P"] = num(P)
    if extras:
        obj["extras"] = {k: [num(v) for v in vals] for k, vals in extras.items()}
    if error is not None:
        obj["error"] = {"step": int(error[0]), "message": str(error[1])}
    p = Path(path)
    _write_atomic(p, json.dumps(obj, allow_nan=False))
    return p


def check_trace(
    trace_obj: Any,
    case: Case,
    *,
    path: str = "trace",
    max_prec: int = 16384,
    required: str | None = None,
    profile: Profile | None = None,
    weaknesses: bool = True,
) -> Any:
    """Decide a parsed trace against its case: an :class:`oracles.conformance.trace.Outcome` with its cause.

    ``required`` is the precision the vectors were written for (their ``expected.precision``): the
    trace is held to its tolerance whatever it declares, and a trace declaring less fails.  A case
    outside ``profile``, or a trace that says ``"unsupported"``, is ``unsupported``.
    """
    why = "" if profile is None else profile.contains(case)
    if why:
        return Outcome("unsupported", message=f"outside the profile: {why}")
    tr = read_trace(trace_obj, case, path)
    if tr is None:
        return Outcome("unsupported", message=f"the implementation says: {str(trace_obj['unsupported'])[:200]}")
    declared = str(trace_obj.get("precision", "binary64"))
    if required is not None:
        u_req = A.PRECISIONS[required]
        if tr.u > u_req:
            out = Outcome(
                "fail",
                "precision",
                None,
                f"the trace declares {declared}, the vectors require {required} (its tolerances are for {required})",
                u=tr.u,
            )
            out.cause, out.cause_detail = "precision-lower-than-declared", out.message
            return out
        tr.u = u_req
    out = decide(tr, case, 1.0, max_prec, weaknesses=weaknesses)
    out.u = tr.u
    if out.failed:
        out.cause, out.cause_detail = diagnose(out, case)
    return out


# -- command line ------------------------------------------------------------------------------------
def _profile_flags(p: argparse.ArgumentParser, *, defaults: bool = True) -> None:
    g = p.add_argument_group("profile (what the implementation supports; see oracles.conformance.profiles)")
    g.add_argument("--n", default="1-4" if defaults else None, help="parameters: N or LO-HI (default 1-4)")
    g.add_argument("--p", default="1-3" if defaults else None, help="outputs per measurement: N or LO-HI (default 1-3)")
    g.add_argument("--P0", default="any", choices=P0_KINDS, help="initial covariances (scaled-identity: 2^j I)")
    g.add_argument("--theta0", default="any", choices=THETA0_KINDS, help="initial estimates")


def _profile(args: argparse.Namespace) -> Profile:
    return Profile.of(
        n=args.n if args.n is not None else (1, 64),
        p=args.p if args.p is not None else (1, 64),
        P0=args.P0,
        theta0=args.theta0,
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="conform_command", metavar="ACTION")
    v = sub.add_parser("vectors", help="write test-vector case files (JSON) with expected trajectories and tolerances")
    v.add_argument("--algorithm", required=True, choices=ALGORITHMS)
    v.add_argument("--out", required=True, type=Path, help="directory for the case files")
    v.add_argument("--count", type=int, default=20, help="number of distinct cases (default 20)")
    v.add_argument("--seed", type=int, default=0)
    v.add_argument("--precision", default="binary64", choices=sorted(_DTYPES), help="format of the tolerances")
    v.add_argument("--max-steps", type=int, default=60, help="longest horizon (default 60)")
    v.add_argument("--no-laws", action="store_true", help="no forgetting-law objects in VRF/VRDF cases")
    v.add_argument("--no-rules", action="store_true", help="no VDF/VRDF/step-size rules")
    _profile_flags(v)
    c = sub.add_parser("check", help="check traces of an implementation against the reference; exit 1 on failure")
    c.add_argument("traces", nargs="+", type=Path, help="trace files (ltf-trace/1)")
    c.add_argument("--vectors", type=Path, required=True, help="directory of the case files")
    c.add_argument("--format", choices=("table", "json"), default="table")
    c.add_argument("--out", type=Path, help="write the report here instead of stdout")
    c.add_argument("--max-bytes", type=int, default=MAX_BYTES, help="size limit of each file read")
    c.add_argument("--strict", action="store_true", help="no weaker formulation accepted (conforms or fails)")
    _profile_flags(c, defaults=False)
    r = sub.add_parser(
        "run",
        help="run oracles.check on a Python factory MODULE:FACTORY; exit 0 iff it passes",
        description="Fuzz a Python implementation: MODULE:FACTORY names a callable factory(theta0, P0, **params) "
        "(SGD: factory(theta0, **params)) importable from the current directory.  Exit 0 iff no case fails, "
        "1 if some case fails, 2 on usage errors.",
    )
    r.add_argument("factory", help="MODULE:FACTORY, e.g. mypkg.rls:make")
    r.add_argument("--algorithm", required=True, choices=ALGORITHMS)
    r.add_argument("--cases", type=int, default=100, help="generated cases (default 100)")
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--precision", choices=sorted(A.PRECISIONS), help="working precision (default: from the dtype)")
    r.add_argument("--max-steps", type=int, default=120, help="longest ordinary horizon (default 120)")
    r.add_argument("--long-horizon", type=int, default=10_000, help="longest long-horizon case (0: none)")
    r.add_argument("--no-laws", action="store_true", help="no forgetting-law objects in VRF/VRDF cases")
    r.add_argument("--no-rules", action="store_true", help="no VDF/VRDF/step-size rules")
    r.add_argument("--strict", action="store_true", help="no weaker formulation accepted (conforms or fails)")
    r.add_argument("--json", type=Path, help="also write the report (ltf-check/2) here")
    r.add_argument("--save-failures", type=Path, help="write each group's minimal case here (ltf-failure/1)")
    _profile_flags(r)


def _load_case(vectors: Path, cid: Any, sha: Any, max_bytes: int) -> tuple[Case, str]:
    if not isinstance(cid, str) or not cid or "/" in cid or "\\" in cid or cid.startswith("."):
        raise CaseFormatError("trace.case", f"expected a case id (a file name in the vector directory), found {cid!r}")
    path = vectors / f"{cid}.json"
    obj = read_json(path, max_bytes)
    if sha is not None:
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        if sha != digest:
            raise CaseFormatError(str(path), f"sha256 {digest} differs from the trace's case_sha256 {sha}")
    exp = obj.get("expected") if isinstance(obj, dict) else None
    prec = exp.get("precision", "binary64") if isinstance(exp, dict) else "binary64"
    if prec not in A.PRECISIONS:
        raise CaseFormatError(str(path) + ".expected.precision", f"expected one of {sorted(A.PRECISIONS)}")
    return case_from_json(obj, str(path)), prec


def load_factory(spec: str) -> Any:
    """The callable named by ``MODULE:FACTORY`` (``MODULE`` importable from the current directory)."""
    import importlib

    mod_name, sep, attr = spec.partition(":")
    if not sep or not mod_name or not attr:
        raise InputError("factory", "MODULE:FACTORY (e.g. mypkg.rls:make)", repr(spec))
    if "" not in sys.path and str(Path.cwd()) not in sys.path:
        sys.path.insert(0, str(Path.cwd()))
    try:
        mod = importlib.import_module(mod_name)
    except Exception as exc:  # noqa: BLE001 - whatever importing the user's module raises
        raise InputError("factory", f"an importable module {mod_name!r}", f"{type(exc).__name__}: {exc}") from None
    obj: Any = mod
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise InputError("factory", f"an attribute {attr!r} of {mod_name}", "no such attribute")
        obj = getattr(obj, part)
    if not callable(obj):
        raise InputError("factory", "a callable factory", type(obj).__name__)
    return obj


def _cmd_run(args: argparse.Namespace) -> int:
    try:
        factory = load_factory(args.factory)
        profile = _profile(args)
    except InputError as exc:
        print(f"ltf conform run: {exc}", file=sys.stderr)
        return 2
    try:
        report = check(
            factory,
            args.algorithm,
            cases=args.cases,
            seed=args.seed,
            precision=args.precision,
            n=profile.n,
            p=profile.p,
            P0=profile.P0,
            theta0=profile.theta0,
            laws=not args.no_laws,
            rules=not args.no_rules,
            length=(1, max(1, args.max_steps)),
            long_horizon=max(0, args.long_horizon),
            weaknesses=not args.strict,
        )
    except InputError as exc:
        print(f"ltf conform run: {exc}", file=sys.stderr)
        return 2
    print(report.summary())
    if args.json:
        _write_atomic(args.json, json.dumps(report.to_json(), indent=1, default=str))
    if args.save_failures:
        args.save_failures.mkdir(parents=True, exist_ok=True)
        for i, g in enumerate(report.groups):
            g.failure.save(args.save_failures / f"{i:02d}-{g.verdict}-{g.cause}.json")
    return 0 if report.passed else 1


def main(args: argparse.Namespace) -> int:
    cmd = getattr(args, "conform_command", None)
    if cmd == "vectors":
        try:
            profile = _profile(args)
        except InputError as exc:
            print(f"ltf conform vectors: {exc}", file=sys.stderr)
            return 2
        paths = write_vectors(
            args.algorithm,
            args.out,
            count=args.count,
            seed=args.seed,
            precision=args.precision,
            length=(1, max(1, args.max_steps)),
            laws=not args.no_laws,
            rules=not args.no_rules,
            profile=profile,
            log=sys.stderr,
        )
        print(f"wrote {len(paths)} case files and index.json to {args.out}")
        return 0
    if cmd == "run":
        return _cmd_run(args)
    if cmd == "check":
        return _cmd_check(args)
    print("usage: ltf conform {vectors,check,run} ... (see ltf conform --help)", file=sys.stderr)
    return 2


def _cmd_check(args: argparse.Namespace) -> int:
    restrict = args.n is not None or args.p is not None or args.P0 != "any" or args.theta0 != "any"
    try:
        profile = _profile(args) if restrict else None
    except InputError as exc:
        print(f"ltf conform check: {exc}", file=sys.stderr)
        return 2
    rows = []
    worst = 0
    for tp in args.traces:
        try:
            obj = read_json(tp, args.max_bytes)
            if not isinstance(obj, dict):
                raise CaseFormatError(str(tp), "expected an object")
            case, required = _load_case(args.vectors, obj.get("case"), obj.get("case_sha256"), args.max_bytes)
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                out = check_trace(
                    obj, case, path=str(tp), required=required, profile=profile, weaknesses=not args.strict
                )
        except (CaseFormatError, InputError) as exc:  # a bad trace, or a case file whose numbers break a range
            msg = str(exc).replace(str(tp), tp.name)
            if isinstance(exc, InputError) and not isinstance(exc, CaseFormatError):
                msg = f"case {obj.get('case')!r}: {msg}"
            rows.append({"trace": str(tp), "status": "error", "message": msg})
            worst = max(worst, 2)
            continue
        row = {
            "trace": str(tp),
            "case": obj.get("case"),
            "verdict": out.verdict,
            "status": out.status,
            "kind": out.kind,
            "cause": out.cause,
            "step": out.step,
            "message": out.message,
            "checked": out.checked,
            "max_error_over_tolerance": out.max_ratio if math.isfinite(out.max_ratio) else repr(out.max_ratio),
            "precision": A.precision_name(out.u),
            "labels": list(case.labels),
        }
        if out.weakness is not None:
            row["weakness"] = out.weakness.to_json()
        if out.agreement is not None and out.checked:
            row["min_lre_theta"] = float(np.min(out.agreement.lre_theta[: out.checked]))
        rows.append(row)
        if out.status == "fail":
            worst = max(worst, 1)
    summary = {v: sum(r.get("verdict") == v for r in rows) for v in VERDICTS}
    summary["unreadable"] = sum(r["status"] == "error" for r in rows)
    if args.format == "json":
        text = json.dumps({"schema": "ltf-conform/2", "summary": summary, "traces": rows}, indent=1)
    else:
        lines = [f"{'trace':30}  {'verdict':24}  {'cause':22}  {'checked':>7}  {'err/tol':>8}  message"]
        for r in rows:
            ratio = r.get("max_error_over_tolerance")
            rtxt = "" if ratio is None else (f"{ratio:.3g}" if isinstance(ratio, float) else str(ratio))
            verdict = r.get("verdict", r["status"])
            lines.append(
                f"{Path(r['trace']).name[:30]:30}  {verdict:24}  {r.get('cause', '')[:22]:22}  "
                f"{r.get('checked', ''):>7}  {rtxt:>8}  {r.get('message', '')[:160]}"
            )
        parts = ", ".join(f"{summary[v]} {v}" for v in VERDICTS if summary[v])
        lines.append(f"\n{len(rows)} traces: {parts or 'none judged'}; {summary['unreadable']} unreadable")
        lines.append(f"{summary['fails']} failed")
        text = "\n".join(lines)
    if args.out:
        _write_atomic(args.out, text + "\n")
    else:
        print(text)
    return worst
