"""NIST StRD linear least-squares tier: the reference RLS against NIST's certified coefficients.

``ltf strd [--format table|json]`` parses the eleven ``.dat`` files of
``../shared/data/nist-strd`` (certified values read from each file's header, never typed in),
fits each dataset's linear model with

* the reference RLS (:class:`oracles.numerics.reference.RLS`, ``lam = 1``) in certified Arb arithmetic,
* the float64 RLS of :mod:`estimators` with the same prior, and with the conventional float
  prior ``P_0 = 1e6 I`` (fixed, not tuned per dataset; a float64 RLS cannot use the reference's
  huge prior: its first update cancels catastrophically), and, as a float64 peer,
  ``numpy.linalg.lstsq`` (SVD of the design matrix),

and reports per dataset the log relative error (LRE) of the certified coefficients.

The prior
---------
RLS minimises (2.11)-(2.12), which adds ``(theta - theta_0)^T P_0^{-1} (theta - theta_0)`` to the
least-squares cost, so its estimate differs from the ordinary least-squares solution
``theta_ols`` NIST certifies.  With ``theta_0 = 0`` and ``P_0 = c I`` the difference (the *bias*)
is, by (2.13),

    theta_K - theta_ols = -(X^T X + I/c)^{-1} theta_ols / c,

so ``||theta_K - theta_ols||_2 <= ||theta_ols||_2 ||(X^T X)^{-1}||_F / c``.  Both norms are
computed exactly from the data (decimal data are exact rationals; the bound is compared squared, so
no rounding enters), and ``c = 10^m`` is the smallest power of ten for which the bound, relative to
the smallest certified coefficient ``min_j |theta_ols,j|``, is at most ``1e-20`` -- five orders of
magnitude below the ``1e-15`` of NIST's 15 digits.

LRE
---
NIST's definition (McCullough 1998): ``LRE = -log10(|q - c| / |c|)`` for a certified value
``c != 0`` (``-log10 |q|`` for ``c = 0``), capped at the number of significant digits of ``c``
(15) and floored at 0.  The table reports the minimum over a dataset's coefficients.

File grammar (explicit, no ``eval``)
------------------------------------
* ``Certified Values (lines A to B)`` and ``Data (lines C to D)`` give the 1-based line ranges;
* ``N Observations``, ``N Parameter(s) (...)``;
* the model line ``y = term + term + ... [+ e]`` with terms ``B<j>`` (intercept), ``B<j>*x``,
  ``B<j>*x<m>`` and ``B<j>*(x**d)``, and ``...`` between two polynomial terms ``B<j>*(x**j)``
  standing for the terms in between;
* certified lines ``B<j>  estimate  sd``, ``Residual Standard Deviation  v``, ``R-Squared  v``;
* the data header ``Data:  y  x1 ...`` (column names) on the line before the data.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from oracles.numerics.backends import ArbBackend, ExactBackend
from oracles.numerics.exact import parse_exact
from oracles.shared import shared_path

__all__ = [
    "FLOAT_PRIOR",
    "Dataset",
    "Term",
    "parse",
    "load_all",
    "data_dir",
    "lre",
    "prior_scale",
    "fit",
    "Fit",
    "add_arguments",
    "main",
    "TARGET_LRE",
]

#: The goal for the reference: LRE >= 14 on every dataset.
TARGET_LRE = 14.0
#: The conventional float64 prior scale ``P_0 = 1e6 I`` of the second float column.
FLOAT_PRIOR = 1e6
#: Required relative bias of the prior (see the module docstring).
BIAS_TARGET = Fraction(1, 10**20)

_NUM = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_RANGE = re.compile(r"(Certified Values|Data)\s*\(lines\s+(\d+)\s+to\s+(\d+)\)")
_OBS = re.compile(r"^\s*(?:Data:)?\s*(\d+)\s+Observations\s*$")
_NPAR = re.compile(r"^\s*(\d+)\s+Parameters?\s*\(")
_PARAM = re.compile(rf"^\s*(B\d+)\s+({_NUM})\s+({_NUM})\s*$")
_RSD = re.compile(rf"^\s*Standard Deviation\s+({_NUM})\s*$")
_R2 = re.compile(rf"^\s*R-Squared\s+({_NUM})\s*$")
_TERM_CONST = re.compile(r"^(B\d+)$")
_TERM_LIN = re.compile(r"^(B\d+)\*(x\d*)$")
_TERM_POW = re.compile(r"^(B\d+)\*\((x\d*)\*\*(\d+)\)$")
_NAME = re.compile(r"^\s*Dataset Name:\s+(\S+)")


class StrdFormatError(ValueError):
    """A ``.dat`` file does not follow the StRD grammar (the message names the file and line)."""


@dataclass(frozen=True)
class Term:
    """One model term ``B<j> * var**power`` (``var = None`` for the intercept)."""

    param: str
    var: str | None
    power: int


@dataclass(frozen=True)
class Dataset:
    """A parsed StRD dataset; numbers are kept as exact rationals (and their decimal strings).

    Attributes
    ----------
    name, path, model
    terms : list of Term
        In the order of the parameters ``B0, B1, ...``.
    certified : dict of str to Fraction
        Certified estimates.
    certified_sd : dict of str to Fraction
    residual_sd, r_squared : Fraction
    columns : list of str
        Data column names (``y`` first).
    rows : list of tuple of str
        Data rows as decimal strings.
    difficulty : str
    digits : int
        Significant digits of the certified estimates.
    """

    name: str
    path: Path
    model: str
    terms: list[Term]
    certified: dict[str, Fraction]
    certified_sd: dict[str, Fraction]
    residual_sd: Fraction
    r_squared: Fraction
    columns: list[str]
    rows: list[tuple[str, ...]]
    difficulty: str = ""
    digits: int = 15

    @property
    def n(self) -> int:
        return len(self.terms)

    @property
    def observations(self) -> int:
        return len(self.rows)

    def y(self) -> list[Fraction]:
        return [Fraction(r[0]) for r in self.rows]

    def design(self) -> list[list[Fraction]]:
        """Exact regressor rows ``phi_k`` (one per observation)."""
        idx = {c: i for i, c in enumerate(self.columns)}
        out = []
        for r in self.rows:
            out.append([Fraction(1) if t.var is None else Fraction(r[idx[t.var]]) ** t.power for t in self.terms])
        return out

    def design_float(self) -> np.ndarray:
        """Float64 regressors as a float64 user would form them: ``float(x) ** d``."""
        idx = {c: i for i, c in enumerate(self.columns)}
        X = np.empty((len(self.rows), self.n))
        for k, r in enumerate(self.rows):
            for j, t in enumerate(self.terms):
                X[k, j] = 1.0 if t.var is None else float(r[idx[t.var]]) ** t.power
        return X

    def certified_vector(self) -> list[Fraction]:
        return [self.certified[t.param] for t in self.terms]


def _err(path: Path, line: int | None, msg: str) -> StrdFormatError:
    where = f"{path.name}" + (f":{line}" if line else "")
    return StrdFormatError(f"{where}: {msg}")


def _parse_model(path: Path, line_no: int, text: str) -> list[Term]:
    body = text.split("=", 1)
    if len(body) != 2 or body[0].strip() != "y":
        raise _err(path, line_no, f"model line must read 'y = ...', found {text.strip()!r}")
    parts = [p.replace(" ", "") for p in body[1].split("+")]
    terms: list[Term | None] = []
    for p in parts:
        if p == "e" or p == "":
            continue
        if p == "...":
            terms.append(None)
            continue
        m = _TERM_CONST.match(p)
        if m:
            terms.append(Term(m.group(1), None, 0))
            continue
        m = _TERM_LIN.match(p)
        if m:
            terms.append(Term(m.group(1), m.group(2), 1))
            continue
        m = _TERM_POW.match(p)
        if m:
            terms.append(Term(m.group(1), m.group(2), int(m.group(3))))
            continue
        raise _err(path, line_no, f"unrecognised model term {p!r}")
    out: list[Term] = []
    for i, t in enumerate(terms):
        if t is not None:
            out.append(t)
            continue
        if i == 0 or i == len(terms) - 1 or terms[i - 1] is None or terms[i + 1] is None:
            raise _err(path, line_no, "'...' must stand between two terms")
        a, b = terms[i - 1], terms[i + 1]
        assert a is not None and b is not None
        ja, jb = int(a.param[1:]), int(b.param[1:])
        if a.var != b.var or a.power != ja or b.power != jb:
            raise _err(path, line_no, "'...' is only read between polynomial terms B<j>*(x**j)")
        out.extend(Term(f"B{j}", a.var, j) for j in range(ja + 1, jb))
    return out


def parse(path: str | Path) -> Dataset:
    """Parse one StRD ``.dat`` file by the grammar in the module docstring.

    Raises
    ------
    StrdFormatError
        Naming the file and line of the first departure from the grammar or an inconsistency
        (counts of observations or parameters, certified names versus model terms).
    """
    path = Path(path)
    lines = path.read_text(encoding="ascii").replace("\r\n", "\n").replace("\r", "\n").split("\n")
    if not lines or not lines[0].startswith("NIST/ITL StRD"):
        raise _err(path, 1, "not a NIST/ITL StRD file")
    name = None
    ranges: dict[str, tuple[int, int]] = {}
    n_obs = n_par = None
    model = None
    model_line = 0
    difficulty = ""
    for i, text in enumerate(lines[:60], start=1):
        m = _NAME.match(text)
        if m and name is None:
            name = m.group(1)
        for m in _RANGE.finditer(text):
            ranges[m.group(1)] = (int(m.group(2)), int(m.group(3)))
        m = _OBS.match(text)
        if m:
            n_obs = int(m.group(1))
        m = _NPAR.match(text.replace("Model:", ""))
        if m:
            n_par = int(m.group(1))
        if "Level of Difficulty" in text:
            difficulty = text.strip().split(" Level")[0]
        if text.strip().startswith("y =") and model is None:
            model, model_line = text.strip(), i
    if name is None or "Certified Values" not in ranges or "Data" not in ranges:
        raise _err(path, None, "missing the dataset name or the line ranges of the header")
    if model is None or n_obs is None or n_par is None:
        raise _err(path, None, "missing the model line, the number of observations or of parameters")
    terms = _parse_model(path, model_line, model)
    if len(terms) != n_par:
        raise _err(path, model_line, f"the model has {len(terms)} terms but the header declares {n_par} parameters")
    c0, c1 = ranges["Certified Values"]
    certified: dict[str, Fraction] = {}
    sd: dict[str, Fraction] = {}
    rsd = r2 = None
    digits = 0
    for i in range(c0, c1 + 1):
        text = lines[i - 1]
        m = _PARAM.match(text)
        if m:
            certified[m.group(1)] = parse_exact(m.group(2))
            sd[m.group(1)] = parse_exact(m.group(3))
            mant = m.group(2).lstrip("+-").split("E")[0].split("e")[0].replace(".", "").lstrip("0")
            digits = max(digits, len(mant))
            continue
        m = _RSD.match(text)
        if m and rsd is None:
            rsd = parse_exact(m.group(1))
            continue
        m = _R2.match(text)
        if m:
            r2 = parse_exact(m.group(1))
    if [t.param for t in terms] != sorted(certified, key=lambda s: int(s[1:])) or set(certified) != {
        t.param for t in terms
    }:
        raise _err(path, c0, f"certified parameters {sorted(certified)} do not match the model's terms")
    if rsd is None or r2 is None:
        raise _err(path, c0, "missing the residual standard deviation or R-squared")
    d0, d1 = ranges["Data"]
    header = lines[d0 - 2].split()
    if not header or header[0] != "Data:":
        raise _err(path, d0 - 1, "the line before the data must be the 'Data:' column header")
    columns = header[1:]
    needed = {t.var for t in terms if t.var is not None} | {"y"}
    if columns[0] != "y" or not needed <= set(columns):
        raise _err(path, d0 - 1, f"data columns {columns} do not provide {sorted(needed)}")
    num = re.compile(rf"^{_NUM}$")
    rows = []
    for i in range(d0, d1 + 1):
        fields = lines[i - 1].split()
        if len(fields) != len(columns) or not all(num.match(f) for f in fields):
            raise _err(path, i, f"expected {len(columns)} numbers, found {lines[i - 1].strip()!r}")
        rows.append(tuple(fields))
    if len(rows) != n_obs:
        raise _err(path, d0, f"{len(rows)} data rows but the header declares {n_obs} observations")
    return Dataset(name, path, model, terms, certified, sd, rsd, r2, columns, rows, difficulty, digits or 15)


def data_dir() -> Path:
    """Where the StRD files are: ``data/nist-strd`` under the shared directory that holds ``.dat``
    files (``$LTF_SHARED``, else ``../shared`` beside the checkout or the current directory; see
    :func:`oracles.shared.shared_path`)."""
    return shared_path("data", "nist-strd", glob="*.dat")


def load_all(directory: str | Path | None = None) -> list[Dataset]:
    """Every ``*.dat`` of the directory, parsed, in NIST's order of difficulty then name."""
    d = Path(directory) if directory is not None else data_dir()
    files = sorted(d.glob("*.dat"))
    if not files:
        raise FileNotFoundError(f"no StRD .dat files in {d}")
    order = {"Lower": 0, "Average": 1, "Higher": 2}
    sets = [parse(f) for f in files]
    return sorted(sets, key=lambda s: (order.get(s.difficulty, 3), s.name))


def lre(q: Any, c: Fraction, digits: int = 15) -> float:
    """NIST's log relative error of a computed value ``q`` against the certified ``c``.

    ``-log10(|q - c| / |c|)`` (``-log10 |q|`` when ``c = 0``), computed exactly from ``q``'s exact
    value (a float, Fraction or backend number), capped at ``digits`` and floored at 0.
    """
    qq = parse_exact(q) if not isinstance(q, Fraction) else q
    err = abs(qq - c) if c != 0 else abs(qq)
    if c != 0:
        err = err / abs(c)
    if err == 0:
        return float(digits)
    v = -(math.log10(err.numerator) - math.log10(err.denominator))
    return float(min(max(v, 0.0), digits))


def _frac_norm2(v: list[Fraction]) -> Fraction:
    return sum((x * x for x in v), Fraction(0))


def prior_scale(ds: Dataset, target: Fraction = BIAS_TARGET) -> tuple[int, float, list[Fraction]]:
    """``(m, bound, theta_ols)``: ``P_0 = 10^m I`` with relative bias bound ``bound <= target``.

    ``theta_ols`` is the exact least-squares solution of the normal equations in rationals;
    ``bound = ||theta_ols||_2 ||(X^T X)^{-1}||_F / (c min_j |theta_ols,j|)`` bounds
    ``max_j |theta_K,j - theta_ols,j| / min_j |theta_ols,j|`` (module docstring).
    """
    ex = ExactBackend()
    X = ex.matrix(ds.design())
    y = ex.column(ds.y())
    XtX = ex.mul(ex.T(X), X)
    theta = ex.solve(XtX, ex.mul(ex.T(X), y))
    th = [ex.to_fraction(x) for x in ex.vector(theta)]
    Minv = ex.inv(XtX)
    fro2 = sum((ex.to_fraction(x) ** 2 for row in ex.rows(Minv) for x in row), Fraction(0))
    smallest = min(abs(x) for x in th)
    if smallest == 0:
        raise ValueError(f"{ds.name}: a least-squares coefficient is exactly 0; relative bias undefined")
    # bound(c)^2 = ||theta||^2 ||M||_F^2 / (c^2 smallest^2) <= target^2
    m = 0
    num2 = _frac_norm2(th) * fro2
    while num2 > (target * Fraction(10) ** m * smallest) ** 2:
        m += 1
    bound = math.sqrt(float(num2 / (Fraction(10) ** m * smallest) ** 2))
    return m, bound, th


@dataclass
class Fit:
    """One dataset's results (LREs per coefficient, minimum first)."""

    name: str
    n: int
    observations: int
    difficulty: str
    prior_exponent: int
    bias_bound: float
    backend: str
    prec: int | None
    rel_radius: float
    lre_reference: list[float]
    lre_float_rls: list[float]
    lre_float_rls_1e6: list[float]
    lre_lstsq: list[float]
    lre_exact_ols: list[float]
    seconds: float
    reference: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d["min_lre_reference"] = min(self.lre_reference)
        d["min_lre_float_rls"] = min(self.lre_float_rls)
        d["min_lre_float_rls_1e6"] = min(self.lre_float_rls_1e6)
        d["min_lre_lstsq"] = min(self.lre_lstsq)
        return d


def fit(ds: Dataset, *, backend: str = "arb", target: float = 1e-20, max_prec: int = 1 << 15) -> Fit:
    """Fit one dataset with the reference RLS (certified Arb or exact), float64 RLS and lstsq."""
    from estimators import RLS as FastRLS
    from estimators import run as fast_run
    from oracles.numerics.reference import RLS, certify_run, run

    t0 = time.perf_counter()
    m, bound, th_ols = prior_scale(ds)
    n = ds.n
    c = 10**m
    phis = ds.design()
    ys = ds.y()
    theta0 = [0] * n
    P0 = [[c if i == j else 0 for j in range(n)] for i in range(n)]
    if backend == "exact":
        traj = run(RLS(theta0, P0, backend="exact"), phis, ys, record_P=False)
        theta, prec, rr = traj.theta[-1], None, 0.0
        bk = ExactBackend()
    elif backend == "arb":
        cert = certify_run(
            lambda b: RLS(theta0, P0, backend=b),
            phis,
            ys,
            target=target,
            outputs=("theta",),
            steps=[len(ys)],
            start_prec=256,
            max_prec=max_prec,
        )
        theta, prec, rr = cert.trajectory.theta[-1], cert.prec, cert.rel_radius
        bk = ArbBackend(prec=prec)
    else:
        raise ValueError(f'backend: expected "arb" or "exact", found {backend!r}')
    cert_vals = ds.certified_vector()
    q_ref = [bk.to_fraction(x) for x in theta]
    Xf = ds.design_float()
    yf = np.array([float(v) for v in ys])

    def float_rls(scale: float) -> np.ndarray:
        try:
            return fast_run(FastRLS(np.zeros(n), scale * np.eye(n)), Xf, yf, record_P=False).theta[-1]
        except ArithmeticError:  # DivergenceError: P lost positive definiteness
            return np.full(n, np.nan)

    with np.errstate(all="ignore"):
        ft, ft6 = float_rls(float(c)), float_rls(FLOAT_PRIOR)
        ls = np.linalg.lstsq(Xf, yf, rcond=None)[0]
    d = ds.digits

    def lres(vals: Any) -> list[float]:
        return [
            0.0 if (isinstance(v, float) and not math.isfinite(v)) else lre(v, cv, d) for v, cv in zip(vals, cert_vals)
        ]

    return Fit(
        ds.name,
        n,
        ds.observations,
        ds.difficulty,
        m,
        float(bound),
        backend,
        prec,
        rr,
        lres(q_ref),
        lres([float(v) for v in ft]),
        lres([float(v) for v in ft6]),
        lres([float(v) for v in ls]),
        lres(th_ols),
        time.perf_counter() - t0,
        [bk.decimal(x, 20) for x in theta],
    )


def _table(fits: list[Fit]) -> str:
    head = (
        "dataset",
        "n",
        "N",
        "difficulty",
        "P0",
        "bias<=",
        "bits",
        "LRE ref",
        "f64 RLS",
        "f64 RLS 1e6",
        "f64 lstsq",
        "exact OLS",
    )
    rows = [head]
    for f in fits:
        rows.append(
            (
                f.name,
                str(f.n),
                str(f.observations),
                f.difficulty,
                f"1e{f.prior_exponent}",
                f"{f.bias_bound:.1e}",
                "exact" if f.prec is None else str(f.prec),
                f"{min(f.lre_reference):.1f}",
                f"{min(f.lre_float_rls):.1f}",
                f"{min(f.lre_float_rls_1e6):.1f}",
                f"{min(f.lre_lstsq):.1f}",
                f"{min(f.lre_exact_ols):.1f}",
            )
        )
    w = [max(len(r[i]) for r in rows) for i in range(len(head))]
    out = ["  ".join(c.ljust(w[i]) if i < 4 else c.rjust(w[i]) for i, c in enumerate(r)) for r in rows]
    out.insert(1, "  ".join("-" * x for x in w))
    worst = min(min(f.lre_reference) for f in fits)
    out.append("")
    out.append(
        f"LRE: minimum over each dataset's certified coefficients (NIST, capped at 15 digits). "
        f"Reference goal >= {TARGET_LRE:g}: {'met' if worst >= TARGET_LRE else 'MISSED'} "
        f"(worst {worst:.1f})."
    )
    out.append("ref: oracles.numerics.reference.RLS (lam = 1, theta0 = 0, P0 = c I), certified in Arb to 'bits';")
    out.append("bias<=: bound")
    out.append("on the prior's relative bias; f64 RLS: estimators.RLS with the same P0 (a diverged run counts 0) and")
    out.append("with P0 = 1e6 I; f64 lstsq: numpy.linalg.lstsq; exact OLS: the normal equations in rationals, i.e. the")
    out.append("ceiling set by NIST's rounding of the certified values to 15 digits.")
    return "\n".join(out)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``ltf strd``."""
    parser.add_argument("--format", choices=("table", "json"), default="table", help="output format")
    parser.add_argument(
        "--backend",
        choices=("arb", "exact"),
        default="arb",
        help="reference arithmetic: certified Arb balls (default) or exact rationals",
    )
    parser.add_argument("--data-dir", default=None, help="directory of the .dat files (default ../shared/...)")
    parser.add_argument("--dataset", action="append", default=None, help="only this dataset (repeatable)")
    parser.add_argument(
        "--fail-below", type=float, default=None, metavar="LRE", help="exit 1 if a reference LRE is below this value"
    )


def main(args: argparse.Namespace) -> int:
    """Run ``ltf strd``."""
    try:
        sets = load_all(args.data_dir)
    except FileNotFoundError as exc:
        print(f"ltf strd: {exc} (give --data-dir or set LTF_SHARED)", file=sys.stderr)
        return 2
    if args.dataset:
        want = {s.lower() for s in args.dataset}
        sets = [s for s in sets if s.name.lower() in want]
        if not sets:
            print(f"ltf strd: no dataset named {args.dataset}", file=sys.stderr)
            return 2
    fits = [fit(s, backend=args.backend) for s in sets]
    if args.format == "json":
        print(json.dumps({"target_lre": TARGET_LRE, "datasets": [f.as_dict() for f in fits]}, indent=2))
    else:
        print(_table(fits))
    if args.fail_below is not None and min(min(f.lre_reference) for f in fits) < args.fail_below:
        return 1
    return 0
