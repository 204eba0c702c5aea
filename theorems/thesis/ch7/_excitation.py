"""What the claims of chapter 7 share: exact sequences ``(S_k) subset N^n``, the RLS error recursion
(7.9)-(7.10), strategies that reach the boundary of the chapter's hypotheses, and evidence from the
excitation kernel (:mod:`oracles.excitation`) about the thesis's sequences.

Exact data
----------
Inputs of the relations are nested lists of exact rationals: ``S`` (a list of ``n x n`` symmetric
matrices, the prefix ``S_0, ..., S_{K-1}``), ``P0`` (``n x n``), ``theta`` (``n``), integers ``k0``,
``N``, ``m`` and rationals ``alpha``.  Everything is computed in flint ``fmpq_mat`` (exact
rationals); eigenvalues come from :mod:`oracles.numerics.exact` (exact when rational, else Arb balls
from the exact characteristic polynomial), the Loewner order is decided exactly.

Strategies
----------
:func:`sequences` draws prefixes from the regimes the chapter's hypotheses allow and its theorems
find hardest: rank-one terms ``c v v^T`` with ``c`` from ``2^-24`` to ``2^24`` (tiny and huge
eigenvalues), zero terms, terms along one fixed direction (rank-deficient sums), full-rank terms,
and directions that turn slowly (barely persistent sums).  :func:`rls_cases` adds ``P_0`` (condition
numbers up to ``2^24``), ``theta~_{k_0}`` and a start ``k_0``; :func:`pe_cases` draws sequences
inside Definition 7 on the prefix (``alpha`` at or just below the smallest window bound);
:func:`bip_cases` draws a BIP prefix with lower bounds ``alpha_m in [0, lambda_min]`` (Definition
10 allows 0).

Kernel evidence
---------------
:class:`Spec` names a sequence of the thesis by a builder and its numeric parameters (the inputs of
a witness); :class:`Certified` is the evidence source of ``claim(checks=...)`` that asks the
independent kernel (:class:`oracles.excitation.kernel.Kernel`) to verify the decider's certificate
for a class and turns it into evidence: *symbolic* when the kernel's proof rests on exact decisions
on the closed forms only, *certified* when it also uses Arb enclosures (sums of series), *exact*
when it rests on exact period sums -- scope *universal*, since the kernel's proof covers every
``k``.  A proof is quick-checked by fuzzing the certificate's own data on the exact prefix
(windows, partial sums, the refuting windows ``j(N, alpha)``) under the same statement key.  When
the kernel establishes the opposite of what the thesis prints, the evidence fails with a witness:
the relation rebuilds the family from the witness's numbers and asks the kernel again.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.excitation import Family, Kernel, decide
from oracles.excitation import grammar as G
from oracles.excitation import linalg as XL
from oracles.excitation import series as SR
from oracles.excitation.definitions import TITLES
from oracles.excitation.kernel import _bip, bip_windows
from oracles.excitation.rls_consequence import error_step
from oracles.numerics.backends import ExactBackend, UndecidableError
from oracles.numerics.exact import is_pd as pd_exact
from oracles.numerics.exact import is_psd, lam_min, parse_exact, qmat
from oracles.numerics.exact import is_psd as psd_exact
from oracles.numerics.exact import to_float as fl
from theorems.engine.claims import Hypothesis, Measure, Relation
from theorems.engine.evidence import Evidence
from theorems.engine.fuzz import fuzz, witness_from

__all__ = [
    "Q",
    "mat",
    "eye",
    "zeros",
    "sqn",
    "col",
    "as_mats",
    "window",
    "partial",
    "psd_exact",
    "pd_exact",
    "rls_path",
    "Pinv_at",
    "x_stages",
    "uniform_relation",
    "H_PSD",
    "H_P0",
    "H_PE",
    "H_BIP",
    "psd_matrix",
    "sequences",
    "rls_cases",
    "pe_cases",
    "bip_cases",
    "pe_window_ok",
    "Spec",
    "decision",
    "Certified",
    "class_relation",
    "quick_relation",
    "kernel_method",
    "KERNEL_TRUST",
    "FUZZ_TRUST",
    "scalar_spec",
    "pulse_spec",
    "fl",
    "generated_spec",
    "GENERATED_QUICK",
    "GENERATED_MORE",
    "Instances",
    "verified",
    "check_safe",
    "horizon",
    "SEQ_REACH",
    "PE_REACH",
    "BIP_REACH",
]

Q = flint.fmpq
FUZZ_TRUST = "hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat; eigenvalues exact or Arb)"
KERNEL_TRUST = {
    "symbolic": "exact decisions on the closed forms (normal forms of the weights, Sturm sequences, p-series comparison)",
    "exact-period": "exact rational arithmetic on a period's matrices",
    "exact": "exact arithmetic on explicit windows",
    "arb": "Arb enclosures (sums of series, irrational constants)",
    "implication": "an implication between the classes (a result of the chapter, see its claim)",
}


# ---- exact matrices ---------------------------------------------------------------------------------
def mat(rows: Any) -> flint.fmpq_mat:
    """An ``fmpq_mat`` from nested rows (a scalar ``s`` is the 1 x 1 matrix ``[[s]]``)."""
    if isinstance(rows, flint.fmpq_mat):
        return rows
    if not isinstance(rows, list | tuple):
        rows = [[rows]]
    return qmat(rows)


def eye(n: int) -> flint.fmpq_mat:
    return flint.fmpq_mat([[int(i == j) for j in range(n)] for i in range(n)])


def zeros(n: int) -> flint.fmpq_mat:
    return flint.fmpq_mat(n, n)


def col(v: Sequence[Any]) -> flint.fmpq_mat:
    return qmat([[x] for x in v])


def sqn(v: flint.fmpq_mat) -> flint.fmpq:
    """Squared Euclidean norm of a column."""
    return (v.transpose() * v)[0, 0]


def as_mats(inputs: Mapping[str, Any], key: str = "S") -> list[flint.fmpq_mat]:
    return [mat(M) for M in inputs[key]]


def window(S: Sequence[flint.fmpq_mat], a: int, b: int) -> flint.fmpq_mat:
    """``sum_{i=a}^{b} S_i`` (zero for an empty range)."""
    out = zeros(S[0].nrows()) if S else zeros(1)
    for i in range(a, b + 1):
        out = out + S[i]
    return out


def partial(S: Sequence[flint.fmpq_mat]) -> list[flint.fmpq_mat]:
    """``[sum_{i<=n} S_i for n = 0..K-1]``."""
    out, acc = [], zeros(S[0].nrows())
    for M in S:
        acc = acc + M
        out.append(acc)
    return out


def Pinv_at(P0inv: flint.fmpq_mat, S: Sequence[flint.fmpq_mat], k: int) -> flint.fmpq_mat:
    """(7.12): ``P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} S_i``."""
    out = P0inv
    for i in range(k):
        out = out + S[i]
    return out


_EXACT = ExactBackend()


def rls_path(
    P0inv: flint.fmpq_mat, S: Sequence[flint.fmpq_mat], theta: flint.fmpq_mat, k0: int = 0
) -> tuple[list[flint.fmpq_mat], list[flint.fmpq_mat]]:
    """``theta~_{k_0}, ..., theta~_K`` by (7.9)-(7.10) from ``theta~_{k_0} = theta`` (the printed
    recursion, :func:`oracles.excitation.consequence.error_step`, in exact rationals), and the
    ``P_k^{-1}`` along it (``P_{k_0}^{-1}`` from (7.12))."""
    Pinv = Pinv_at(P0inv, S, k0)
    ths, Ps = [theta], [Pinv]
    th = theta
    for k in range(k0, len(S)):
        th, Pinv = error_step(_EXACT, th, Pinv, S[k])
        ths.append(th)
        Ps.append(Pinv)
    return ths, Ps


# ---- the sequence X: PE, and not uniformly stable ----------------------------------------------------------
def x_stages(C: Fraction | None = None, *, cap: int = 64) -> tuple[list[flint.fmpq_mat], list[tuple[int, int, Any]]]:
    """The sequence X in ``N^2`` (``P_0 = I``) up to the first stage whose one-step growth exceeds ``C``
    (all ``cap`` stages when ``C`` is None), and per stage ``(k_0, k, |theta~_k|^2 / |theta~_{k_0}|^2)``.

    Stage ``j`` (``m = 4^j``): ``S_{2j-2} = T_j diag(1, m^2)`` and ``S_{2j-1} = t_j u u^T``, ``u = (1, -m)``,
    ``t_j = 10^4 T_j m^2``, ``T_1 = 1``, ``T_{j+1} = 10^4 t_j m^2``.  From ``theta~_{2j-1} = e_2`` (7.9) gives
    ``theta~_{2j} = P_{2j} P_{2j-1}^{-1} e_2`` of norm about ``m / 2``: the huge step along ``u``, which is
    ``P_{2j-1}^{-1/2}`` applied to a direction at 45 degrees to the eigenvectors of the (nearly diagonal, very
    ill-conditioned) ``P_{2j-1}^{-1}``, sends ``e_2`` to nearly ``(m/2)(1, 1/m)``.  X does not depend on ``C``.
    Every window of two steps contains some ``S_{2j-2} >= I``: X is PE with ``N = 1``, ``alpha = 1``."""
    A = eye(2)
    T = flint.fmpq(1)
    S: list[flint.fmpq_mat] = []
    out: list[tuple[int, int, Any]] = []
    e2 = flint.fmpq_mat([[0], [1]])
    C2 = None if C is None else Q(C.numerator**2, C.denominator**2)
    for j in range(1, cap + 1):
        m = 4**j
        D = flint.fmpq_mat([[T, 0], [0, T * m * m]])
        t = T * m * m * 10**4
        u = flint.fmpq_mat([[1], [-m]])
        R1 = t * (u * u.transpose())
        S += [D, R1]
        A1 = A + D
        A2 = A1 + R1
        y = A2.inv() * (A1 * e2)  # (7.9) from k_0 = 2j - 1, theta~_{k_0} = e_2
        out.append((2 * j - 1, 2 * j, sqn(y)))
        A = A2
        T = t * m * m * 10**4
        if C2 is not None and out[-1][2] > C2:
            break
    return S, out


def uniform_relation(name: str, text: str) -> Relation:
    """``margin = C - (growth of the first stage of X exceeding C)``: fails for every ``C`` (the stages' growth
    ``~ 4^j / 2`` is unbounded); inputs ``{"C"}``."""

    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        C = Fraction(inputs["C"])
        S, stages = x_stages(C)
        k0, k, r2 = stages[-1]
        if not pe_window_ok(S, 1, Q(1)):
            raise AssertionError("X lost Definition 7 with N = 1, alpha = 1 (a bug)")
        with flint.ctx.workprec(128):
            growth = flint.arb(r2).sqrt()
            margin = flint.arb(Q(C.numerator, C.denominator)) - growth
        return Measure(
            margin=margin,
            test=">=0",
            quantities={"stage j": len(stages), "k_0": k0, "k": k, "|theta~_k| / |theta~_k0|": growth, "C": C},
            scale=float(C),
        )

    return Relation(
        name, text, fn, trust="exact rational arithmetic on the stages of X (the same sequence for every C)"
    )


# ---- hypotheses -------------------------------------------------------------------------------------
def _h_psd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(psd_exact(M) for M in as_mats(inputs))


H_PSD = Hypothesis("(S_k) subset N^n", "every S_k is symmetric positive semidefinite (S_k = phi_k^T phi_k)", _h_psd)


def _h_p0(b: Any, inputs: Mapping[str, Any]) -> bool:
    return pd_exact(mat(inputs["P0"]))


H_P0 = Hypothesis("P_0 in P^n", "P_0 is symmetric positive definite", _h_p0)


def pe_window_ok(S: Sequence[flint.fmpq_mat], N: int, alpha: flint.fmpq) -> bool:
    """Definition 7 on the prefix: every complete window ``j..j+N`` sums to ``>= alpha I``."""
    n = S[0].nrows()
    for j in range(len(S) - N):
        if not is_psd(window(S, j, j + N) - alpha * eye(n)):
            return False
    return True


def _h_pe(b: Any, inputs: Mapping[str, Any]) -> bool:
    N, alpha = int(Fraction(inputs["N"])), _num(inputs["alpha"])
    S = as_mats(inputs)
    return N >= 0 and alpha > 0 and len(S) > N and pe_window_ok(S, N, alpha)


H_PE = Hypothesis(
    "Definition 7 (PE)",
    "alpha > 0, N in N_0, and sum_{i=0}^N S_{i+j} >= alpha I_n for every window j..j+N of the prefix",
    _h_pe,
)


def _h_bip(b: Any, inputs: Mapping[str, Any]) -> bool:
    """Definition 10's data on a prefix: windows of the given lengths from 0 (a BIP prefix),
    ``alpha_m >= 0`` and ``sum_{W_m} S >= alpha_m I``."""
    S = as_mats(inputs)
    lengths = [int(Fraction(x)) for x in inputs["L"]]
    alphas = [_num(a) for a in inputs["alpha"]]
    if len(alphas) != len(lengths) or any(x < 1 for x in lengths) or sum(lengths) > len(S):
        return False
    a = 0
    n = S[0].nrows()
    for Lm, al in zip(lengths, alphas):
        if al < 0 or not is_psd(window(S, a, a + Lm - 1) - al * eye(n)):
            return False
        a += Lm
    return True


H_BIP = Hypothesis(
    "Definition 10 (a BIP and its bounds)",
    "W_m consecutive bounded intervals from 0 (lengths L_m >= 1), alpha_m in [0, inf), sum_{i in W_m} S_i >= alpha_m I",
    _h_bip,
)


# ---- strategies -------------------------------------------------------------------------------------
_DIRS = [(1, 0, 0), (0, 1, 0), (1, 1, 0), (1, -1, 0), (2, 1, 1), (1, -2, 3), (0, 1, -1), (3, 1, -2)]


@st.composite
def psd_matrix(draw: Any, n: int, *, scale: tuple[int, int] = (-24, 24)) -> list[list[Fraction]]:
    """A rational positive-semidefinite ``n x n`` matrix: ``c v v^T`` (c from ``2^scale``), a sum of
    two such terms, zero, or a full-rank diagonal-plus-rank-one matrix."""
    kind = draw(st.sampled_from(["rank1", "rank1", "two", "zero", "full"]))
    if kind == "zero":
        return [[Fraction(0)] * n for _ in range(n)]

    def r1() -> list[list[Fraction]]:
        v = [Fraction(draw(st.integers(-3, 3))) for _ in range(n)]
        if not any(v):
            v[draw(st.integers(0, n - 1))] = Fraction(1)
        c = Fraction(2) ** draw(st.integers(*scale))
        return [[c * v[i] * v[j] for j in range(n)] for i in range(n)]

    if kind == "rank1":
        return r1()
    if kind == "two":
        A, B = r1(), r1()
        return [[A[i][j] + B[i][j] for j in range(n)] for i in range(n)]
    A = r1()
    d = [Fraction(2) ** draw(st.integers(*scale)) for _ in range(n)]
    return [[A[i][j] + (d[i] if i == j else 0) for j in range(n)] for i in range(n)]


@st.composite
def sequences(draw: Any, n: tuple[int, int] = (1, 3), length: tuple[int, int] = (1, 10)) -> dict[str, Any]:
    """``{"S": [...]}``: a prefix from one of the regimes of the module docstring."""
    nn = draw(st.integers(*n))
    K = draw(st.integers(*length))
    regime = draw(st.sampled_from(["mixed", "one-direction", "turning", "tiny-huge"]))
    if regime == "mixed":
        S = [draw(psd_matrix(nn)) for _ in range(K)]
    elif regime == "one-direction":
        v = [Fraction(x) for x in _DIRS[draw(st.integers(0, len(_DIRS) - 1))][:nn]]
        if not any(v):
            v[0] = Fraction(1)
        cs = [Fraction(2) ** draw(st.integers(-12, 12)) for _ in range(K)]
        S = [[[c * v[i] * v[j] for j in range(nn)] for i in range(nn)] for c in cs]
    elif regime == "turning":  # directions (1, t) with t -> 0: the sum becomes barely persistent
        S = []
        for _k in range(K):
            t = Fraction(1, 2 ** draw(st.integers(0, 12)))
            v = [Fraction(1)] + [t**i for i in range(1, nn)]
            S.append([[v[i] * v[j] for j in range(nn)] for i in range(nn)])
    else:
        S = [draw(psd_matrix(nn, scale=(-40, 40))) for _ in range(K)]
    return {"S": S}


@st.composite
def spd(draw: Any, n: int, *, decades: int = 24) -> list[list[Fraction]]:
    """A rational symmetric positive-definite matrix ``D + c v v^T`` (condition up to ``2^decades``)."""
    d = [Fraction(2) ** draw(st.integers(-decades // 2, decades // 2)) for _ in range(n)]
    v = [Fraction(draw(st.integers(-2, 2))) for _ in range(n)]
    c = Fraction(2) ** draw(st.integers(-decades // 2, decades // 2))
    return [[(d[i] if i == j else 0) + c * v[i] * v[j] for j in range(n)] for i in range(n)]


@st.composite
def rls_cases(
    draw: Any, n: tuple[int, int] = (1, 3), length: tuple[int, int] = (1, 10), start: bool = True
) -> dict[str, Any]:
    """``{"P0", "S", "theta", "k0"}``: a prefix, an initial covariance and an error at time ``k0``."""
    seq = draw(sequences(n, length))
    nn = len(seq["S"][0])
    K = len(seq["S"])
    theta = [Fraction(draw(st.integers(-4, 4))) for _ in range(nn)]
    if not any(theta):
        theta[0] = Fraction(1)
    return {
        "P0": draw(spd(nn)),
        "S": seq["S"],
        "theta": theta,
        "k0": draw(st.integers(0, K - 1)) if start else 0,
    }


def _det_lower(A: flint.fmpq_mat) -> flint.fmpq:
    """A rational lower bound of ``lambda_min`` of a positive-semidefinite ``A``: ``det / tr^(n-1)``
    (``lambda_min lambda_max^(n-1) >= det``), exact for ``n = 1``."""
    n = A.nrows()
    if n == 1:
        return A[0, 0]
    tr = sum((A[i, i] for i in range(n)), Q(0))
    if tr == 0:
        return Q(0)
    return A.det() / tr ** (n - 1)


@st.composite
def pe_cases(draw: Any, n: tuple[int, int] = (1, 3), length: tuple[int, int] = (2, 12)) -> dict[str, Any]:
    """``{"S", "N", "alpha"}`` inside Definition 7 on the prefix: a cycle of spanning directions of
    period ``T <= N + 1`` with drawn weights (some tiny), plus extra terms; ``alpha`` is the smallest
    certified window bound times a factor in ``(0, 1]`` (often exactly 1: the boundary)."""
    nn = draw(st.integers(*n))
    N = draw(st.integers(nn - 1, nn + 3))
    K = draw(st.integers(max(length[0], N + 1), max(length[1], N + 2)))
    T = draw(st.integers(nn, N + 1))
    dirs = [
        [Fraction(int(i == j % nn)) + (Fraction(draw(st.integers(-1, 1))) if i != j % nn else 0) for i in range(nn)]
        for j in range(T)
    ]
    S = []
    for k in range(K):
        v = dirs[k % T]
        c = Fraction(2) ** draw(st.integers(-8, 8))
        M = [[c * v[i] * v[j] for j in range(nn)] for i in range(nn)]
        if draw(st.integers(0, 3)) == 0:
            E = draw(psd_matrix(nn, scale=(-8, 8)))
            M = [[M[i][j] + E[i][j] for j in range(nn)] for i in range(nn)]
        S.append(M)
    Sm = [mat(M) for M in S]
    low = min(_det_lower(window(Sm, j, j + N)) for j in range(K - N))
    f = draw(st.sampled_from([Fraction(1), Fraction(1), Fraction(1, 2), Fraction(1, 1000)]))
    alpha = parse_exact(low) * f
    if alpha <= 0:
        alpha = Fraction(1, 2**60)
    return {"S": S, "N": N, "alpha": alpha}


@st.composite
def bip_cases(draw: Any, n: tuple[int, int] = (1, 3), windows: tuple[int, int] = (1, 6)) -> dict[str, Any]:
    """``{"S", "L", "alpha"}``: a prefix cut into consecutive windows of lengths ``L_m`` (a BIP prefix)
    with bounds ``alpha_m in [0, lambda_min(sum_{W_m} S)]`` (0 allowed, as Definition 10 allows)."""
    nn = draw(st.integers(*n))
    M = draw(st.integers(*windows))
    lengths = [draw(st.integers(1, 4)) for _ in range(M)]
    K = sum(lengths)
    S = draw(sequences((nn, nn), (K, K)))["S"]
    Sm = [mat(x) for x in S]
    alphas, a = [], 0
    for Lm in lengths:
        low = _det_lower(window(Sm, a, a + Lm - 1))
        f = draw(st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(0)]))
        alphas.append(parse_exact(low) * f)
        a += Lm
    return {"S": S, "L": lengths, "alpha": alphas}


# ---- the thesis's sequences and the kernel ----------------------------------------------------------
@dataclass(frozen=True)
class Spec:
    """A sequence of the thesis: ``build(params)`` gives the family; ``params`` are the numbers that
    name it (the inputs of a witness), ``label`` how the thesis prints it."""

    key: str
    label: str
    build: Callable[[Mapping[str, Any]], Family]
    params: Mapping[str, Any] = field(default_factory=dict)

    def family(self, params: Mapping[str, Any] | None = None) -> Family:
        key = (self.key, _frozen(params if params is not None else self.params))
        if key not in _FAMILIES:
            if len(_FAMILIES) > 256:
                _FAMILIES.clear()
            _FAMILIES[key] = self.build(dict(key[1]))
        return _FAMILIES[key]


_FAMILIES: dict[tuple[str, Any], Family] = {}


def _frozen(params: Mapping[str, Any]) -> tuple[tuple[str, Any], ...]:
    def fz(v: Any) -> Any:
        if isinstance(v, list | tuple):
            return tuple(fz(x) for x in v)
        return Fraction(v)

    return tuple(sorted((k, fz(v)) for k, v in params.items()))


@lru_cache(maxsize=64)
def _decision(fam: Family) -> Any:
    return decide(fam)


def decision(spec: Spec, params: Mapping[str, Any] | None = None) -> Any:
    """The deciders' classification of the spec's family (cached per process)."""
    return _decision(spec.family(params))


def _qt(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"({x.numerator}/{x.denominator})"


def scalar_spec(key: str, label: str, *, p: Any = 1, a: Any = 1, repeat: Any = 1) -> Spec:
    """``S_k = (floor(k / repeat) + a)^(-p)`` (``p``, ``a`` rational, ``repeat`` a positive integer)."""

    def build(q: Mapping[str, Any]) -> Family:
        p_, a_, r_ = Fraction(q["p"]), Fraction(q["a"]), Fraction(q["repeat"])
        if a_ <= 0 or r_.denominator != 1 or r_ < 1 or abs(p_) > 20:
            raise ValueError("a > 0, repeat a positive integer, |p| <= 20")
        return Family.scalar(f"(k + {_qt(a_)})^(-{_qt(p_)})", repeat=int(r_), name=label)

    return Spec(key, label, build, {"p": Fraction(p), "a": Fraction(a), "repeat": Fraction(repeat)})


def pulse_spec(key: str, label: str, weight: str, values: Sequence[Any] | None = None, **params: Any) -> Spec:
    """Pulses at ``k = m(m+3)/2`` (the ``m``-th nonzero term followed by ``m + 1`` zeros) with weight
    ``weight`` (a closed form in ``m`` and the parameter names, e.g. ``"ratio^m"``)."""

    def build(q: Mapping[str, Any]) -> Family:
        w = weight
        for name, v in q.items():
            w = w.replace(name, _qt(Fraction(v)))
        return Family.pulses("m*(m+3)/2", w, name=label)

    return Spec(key, label, build, {k: Fraction(v) for k, v in params.items()})


def kernel_method(trust: Sequence[str]) -> str:
    """The evidence method of a kernel proof: symbolic (closed forms only), certified (Arb), exact."""
    t = set(trust)
    if "arb" in t:
        return "certified"
    if "symbolic" in t:
        return "symbolic"
    return "exact"


def _verified(spec: Spec, params: Mapping[str, Any], cls: str) -> tuple[Any, Any, Any]:
    """``(family, certificate, kernel verdict)`` of ``cls`` for the spec's family; raises
    :class:`UndecidableError` when the deciders leave it undecided."""
    fam = spec.family(params)
    d = _decision(fam)
    cert = d.certificates.get(cls)
    if cert is None:
        raise UndecidableError(f"{cls} undecided for {fam.describe()}: {d.undecided.get(cls, '?')}")
    kern = Kernel(fam, {(c.cls, c.holds): c for c in d.certificates.values()})
    v = kern.verify(cert)
    if not v.ok:
        raise UndecidableError(f"the kernel does not accept the {cls} certificate: {v.reason}")
    return fam, cert, v


def class_relation(spec: Spec, cls: str, printed: bool, *, name: str | None = None) -> Relation:
    """``margin = +1`` when the kernel establishes what the thesis prints (``cls`` holds iff
    ``printed``) for the family named by the inputs, ``-1`` when it establishes the opposite."""
    word = "has" if printed else "lacks"

    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        fam, cert, v = _verified(spec, inputs, cls)
        ok = cert.holds == printed
        return Measure(
            margin=Fraction(1 if ok else -1),
            test=">0",
            quantities={
                "family": fam.describe(),
                "certificate": f"{cls} {'holds' if cert.holds else 'fails'} by {cert.method}",
                "kernel trust": ", ".join(sorted(v.trust)),
            },
        )

    return Relation(
        name or f"{spec.key}-{word}-{cls}",
        f"{spec.label} {word} {cls} ({TITLES[cls]}): decided by the kernel on the family",
        fn,
        trust="the excitation kernel (oracles.excitation.kernel) re-deriving the certificate from the closed forms",
    )


def _quad(W: Any, x: Sequence[Fraction]) -> Any:
    if isinstance(W, flint.arb_mat):
        n = len(x)
        xs = [SR.arb_of(v) for v in x]
        return sum((xs[i] * W[i, j] * xs[j] for i in range(n) for j in range(n)), flint.arb(0))
    return XL.quad(W, x)


def _bound(mu: Any, lower_json: Any, m: int) -> Any:
    """``mu lower(m)``: exact when every monomial is rational at ``m``, else an Arb ball."""
    lower = SR.MonoSum.from_json(lower_json)
    vals = [t.exact(m) for t in lower.terms]
    if all(v is not None for v in vals):
        return _num(Fraction(mu) * sum(vals, Fraction(0)))
    with flint.ctx.workprec(SR.PREC):
        return SR.arb_of(Fraction(mu)) * lower.arb(m)


def _acc(total: Any, q: Any, w: int) -> Any:
    """``total + w q`` exactly, or as a ball when either is a ball."""
    if isinstance(total, Fraction) and isinstance(q, Fraction):
        return total + w * q
    t = SR.arb_of(total) if isinstance(total, Fraction) else total
    return t + (SR.arb_of(q) if isinstance(q, Fraction) else q) * w


def _lmin_window(fam: Family, a: int, b: int) -> Any:
    """``lambda_min(sum_{i=a}^{b} S_i)``: exact/Arb from the exact prefix (Arb matrices: a ball)."""
    pre = fam.prefix(b + 1)
    W: Any = XL.zeros(fam.n)
    arb = False
    for i in range(a, b + 1):
        M = pre.mats[i]
        if isinstance(M, flint.arb_mat) or arb:
            W = XL.to_arb(W) + (M if isinstance(M, flint.arb_mat) else XL.to_arb(M))
            arb = True
        else:
            W = XL.add(W, M)
    return lam_min(W if arb else qmat([list(r) for r in W]))


def _num(x: Any) -> Any:
    """An exact ``fmpq`` (or a ball as it is) from a Fraction, an int or an ``fmpq``."""
    if isinstance(x, flint.arb | flint.fmpq):
        return x
    f = Fraction(x)
    return Q(f.numerator, f.denominator)


def quick_relation(spec: Spec, cls: str, *, name: str | None = None, horizon: int = 2000) -> Relation:
    """The certificate's own data checked at one index of the exact prefix (the quick-check of a
    kernel proof): inputs ``{"i"}`` (a window, a step) or ``{"N", "alpha"}`` (a PE refutation)."""

    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        fam, cert, _ = _verified(spec, spec.params, cls)
        d = cert.data
        m = cert.method
        if m == "vanishing-direction":  # for N, alpha: the window j(N, alpha) .. j + N is below alpha
            N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
            if N < 0 or alpha <= 0:
                return Measure(outside="alpha > 0, N in N_0")
            j = G.evaluate_number(G.parse(d["window"], variables=("N", "alpha")), {"N": N, "alpha": alpha})
            j = int(j)
            if j + N > horizon:
                return Measure(outside=f"window beyond the exact horizon {horizon}")
            x = XL.qvec(d["x"] if isinstance(d["x"], list) else [d["x"]])
            pre = fam.prefix(j + N + 1)
            val: Any = Fraction(0)
            for i in range(j, j + N + 1):
                val = _acc(val, _quad(pre.mats[i], x), 1)
            nx = sum((v * v for v in x), Fraction(0))
            return Measure(
                margin=_num(alpha * nx) - _num(val),
                test=">0",
                quantities={"j": j, "x^T window x": _num(val), "alpha |x|^2": _num(alpha * nx)},
                scale=float(alpha * nx),
            )
        i = int(Fraction(inputs["i"]))
        if i < 0:
            return Measure(outside="i in N_0")
        if m in ("summable-direction", "weighted-summable-direction"):
            if i > horizon:
                return Measure(outside=f"beyond the exact horizon {horizon}")
            x = XL.qvec(d["x"] if isinstance(d["x"], list) else [d["x"]])
            pre = fam.prefix(i + 1)
            tot: Any = Fraction(0)
            for k in range(i + 1):
                tot = _acc(tot, _quad(pre.mats[k], x), (k + 1) if m == "weighted-summable-direction" else 1)
            bound = Fraction(d["bound"])
            return Measure(
                margin=_num(bound) - _num(tot),
                test=">=0",
                quantities={"partial sum": _num(tot), "bound": _num(bound)},
                scale=float(bound),
            )
        if m == "bip":
            bip = _bip(d["bip"], "bip", fam)
            wins = bip_windows(bip, fam, i + 1, limit=horizon)
            if len(wins) <= i:
                return Measure(outside=f"window W_{i} beyond the exact horizon {horizon}")
            a, e = wins[i]
            lo = _lmin_window(fam, a, e)
            if "inf" in d and (cert.cls in ("MEOP", "OP") or bip["kind"] == "dyadic"):
                want: Any = _num(d["inf"])
            else:
                want = _bound(d["mu"], d["lower"], i)
            return Measure(
                margin=_num(lo) - want,
                test=">=0",
                quantities={"window": f"{a}..{e}", "lambda_min": _num(lo), "bound": want},
                scale=max(fl(want), 1e-300),
            )
        if m == "growing-windows":
            T = int(d["T"])
            e = i + T * (i + 1) - 1
            if e > horizon:
                return Measure(outside=f"beyond the exact horizon {horizon}")
            lo = _lmin_window(fam, i, e)
            want = _bound(d["mu"], d["lower"], i)
            return Measure(
                margin=_num(lo) - want,
                test=">=0",
                quantities={"window": f"{i}..{e}", "lambda_min": _num(lo), "alpha_k": want},
                scale=max(fl(want), 1e-300),
            )
        if m == "periodic-minorant":
            N = int(d["N"])
            if i + N > horizon:
                return Measure(outside=f"beyond the exact horizon {horizon}")
            lo = _lmin_window(fam, i, i + N)
            alpha = _num(Fraction(d["alpha"]))
            return Measure(margin=_num(lo) - alpha, test=">=0", quantities={"lambda_min": _num(lo)}, scale=fl(alpha))
        if m == "spanning":
            from oracles.excitation import analysis as AN

            kern = Kernel(fam)
            infos = [AN.term_info(fam)[t] for t in d["terms"]]
            e = kern._span_end(infos, i)
            if e > horizon:
                return Measure(outside=f"beyond the exact horizon {horizon}")
            lo = _lmin_window(fam, i, e)
            return Measure(margin=_num(lo), test=">0", quantities={"window": f"{i}..{e}", "lambda_min": _num(lo)})
        raise UndecidableError(f"no quick check for the {m} certificate of {cls}")

    return Relation(
        name or f"{spec.key}-{cls}-data",
        f"{spec.label}: the {cls} certificate's data on the exact prefix (windows, partial sums, refuting windows)",
        fn,
        trust="exact rationals (Arb for irrational weights) on the exact prefix of the family",
    )


def _quick_strategy(spec: Spec, cls: str, horizon: int) -> Any:
    d = decision(spec)
    cert = d.certificates.get(cls)
    if cert is not None and cert.method == "vanishing-direction":
        return st.fixed_dictionaries(
            {
                "N": st.integers(0, 12),
                "alpha": st.sampled_from([Fraction(1, 2**e) for e in range(0, 10)] + [Fraction(3, 4), Fraction(2)]),
            }
        )
    top = {"bip": 40, "growing-windows": 200, "summable-direction": horizon, "weighted-summable-direction": horizon}
    hi = top.get(cert.method if cert is not None else "", 200)
    if cert is not None and cert.method == "bip" and cert.data.get("bip", {}).get("kind") == "dyadic":
        return st.fixed_dictionaries({"i": st.integers(0, 5)})  # dyadic groups double: W_6 is beyond the horizon
    return st.fixed_dictionaries({"i": st.one_of(st.integers(0, 12), st.integers(0, hi))})


@dataclass(frozen=True)
class Certified:
    """Evidence source: the kernel-verified classification of one of the thesis's sequences.

    ``printed`` is what the thesis says (``True``: the sequence has ``cls``; ``False``: it lacks
    it).  Holding evidence is universal (the kernel's proof covers every ``k``) and quick-checked by
    fuzzing the certificate's data under the same statement key; failing evidence carries a witness
    of the spec's numbers.  ``instance=True`` marks the sequence as one instance of a statement about
    all sequences (scope ``instances``: it supports the statement, never proves it).
    """

    spec: Spec
    cls: str
    printed: bool
    statement: str = ""
    what: str = ""
    instance: bool = False
    role: str = "statement"
    quick: bool = True
    horizon: int = 400

    @property
    def key(self) -> str:
        return self.statement or f"{self.spec.key}-{'has' if self.printed else 'lacks'}-{self.cls}"

    def describe(self) -> tuple[str, str]:
        says = "is" if self.printed else "is not"
        scope = " (one instance of a statement about all sequences)" if self.instance else ""
        return (
            f"{self.spec.label} {says} {self.cls}: the excitation kernel's certificate, re-verified{scope}, its data "
            "quick-checked on exact prefixes",
            "the excitation kernel (oracles.excitation.kernel: exact rationals, sympy limits, certified bounds)",
        )

    @property
    def relations(self) -> tuple[Relation, ...]:
        out = (class_relation(self.spec, self.cls, self.printed, name=self.key),)
        if self.quick:
            out += (quick_relation(self.spec, self.cls, name=self.key + "-data", horizon=self.horizon),)
        return out

    def evidence(self, ctx: Any) -> Iterator[Evidence]:
        rel, *rest = self.relations
        try:
            fam, cert, v = _verified(self.spec, self.spec.params, self.cls)
        except UndecidableError as exc:
            yield Evidence(
                "exact",
                "inconclusive",
                f"{self.spec.label}: {exc}",
                trusts=("the excitation deciders",),
                statement=self.key,
                role=self.role,
            )
            return
        method = kernel_method(sorted(v.trust))
        trusts = tuple(KERNEL_TRUST[t] for t in sorted(v.trust)) + (
            f"certificate {cert.method} verified by oracles.excitation.kernel.Kernel",
        )
        what = self.what or f"{self.spec.label} {'has' if self.printed else 'lacks'} {self.cls}"
        detail = "; ".join(v.details[:4])
        scope = "instances" if self.instance else "universal"
        if cert.holds == self.printed:
            yield Evidence(
                method,
                "holds",
                f"{what}: the kernel verifies the {cert.method} certificate ({detail})",
                scope=scope,
                trusts=trusts,
                statement=self.key,
                role=self.role,
                details={"certificate": cert.to_json()},
            )
            if self.quick and rest:
                q = rest[0]
                yield fuzz(
                    ctx,
                    q,
                    _quick_strategy(self.spec, self.cls, self.horizon),
                    statement=self.key,
                    examples=ctx.budget.scaled(10, 40, 200),
                    note=f"quick-check of the {cert.method} certificate on the exact prefix",
                )
            return
        w = witness_from(ctx.claim_id, ctx.guarded(rel), dict(self.spec.params), found_by="the excitation kernel")
        yield Evidence(
            method,
            "fails" if w is not None else "inconclusive",
            f"{what} is false: the kernel verifies that {self.cls} {'holds' if cert.holds else 'fails'} "
            f"({cert.method}: {detail})",
            scope="given" if not self.instance else "instances",
            trusts=trusts,
            statement=self.key,
            witness=w,
            role=self.role,
            details={"certificate": cert.to_json()},
        )


# ---- families of the generator, and theorems checked on certified families ------------------------------------
def generated_spec(level: int, kind: str, n: int, seed: int = 0) -> Spec:
    """The generator's seeded family ``kind`` at ``level`` in ``N^n`` (:func:`oracles.excitation.generator.build`)."""
    import numpy as np

    from oracles.excitation.generator import FAMILIES, build

    kinds = FAMILIES[level]

    def make(q: Mapping[str, Any]) -> Family:
        lv, kd, nn, sd = (int(Fraction(q[x])) for x in ("level", "kind", "n", "seed"))
        if lv not in FAMILIES or not (0 <= kd < len(FAMILIES[lv])) or not (1 <= nn <= 3) or not (0 <= sd < 2**16):
            raise ValueError("level, kind, n in 1..3, seed in 0..65535")
        fam, _ = build(lv, FAMILIES[lv][kd], nn, np.random.default_rng([sd, lv, nn, 0]), {})
        return fam

    params = {"level": level, "kind": kinds.index(kind), "n": n, "seed": seed}
    return Spec(
        f"gen-{level}-{kind}-n{n}-s{seed}", f"the generator's {kind} family (level {level}, n = {n})", make, params
    )


#: one family per level of the hierarchy, n = 2 (quick), and n = 1, 2 of every kind (standard and deep)
GENERATED_QUICK = (
    generated_spec(5, "periodic", 2),
    generated_spec(4, "pulses", 2),
    generated_spec(3, "summable", 2),
    generated_spec(2, "fast", 2),
    generated_spec(1, "finite", 2),
)
GENERATED_MORE = (
    generated_spec(5, "periodic", 1),
    generated_spec(5, "rotation", 2),
    generated_spec(4, "decay", 1),
    generated_spec(4, "decay", 2),
    generated_spec(4, "pulses", 1),
    generated_spec(4, "rotation-decay", 2),
    generated_spec(3, "summable", 1),
    generated_spec(2, "fast", 1),
    generated_spec(1, "finite", 1),
)

Check = Callable[[Family, Any, Any], tuple[bool | None, str, frozenset[str]]]


def _instance_relation(spec: Spec, check: Check, name: str, what: str) -> Relation:
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        fam = spec.family(inputs)
        d = _decision(fam)
        kern = Kernel(fam, {(c.cls, c.holds): c for c in d.certificates.values()})
        ok, note, _ = check(fam, d, kern)
        if ok is None:
            raise UndecidableError(note)
        return Measure(
            margin=Fraction(1 if ok else -1), test=">0", quantities={"family": fam.describe(), "check": note}
        )

    return Relation(name, f"{what}: {spec.label}", fn, trust="the excitation kernel and exact prefixes")


@dataclass(frozen=True)
class Instances:
    """Evidence source: a statement about every sequence checked on certified families (the thesis's and the
    generator's), each by ``check(family, decision, kernel) -> (ok, note, trust tags)``; scope ``instances``
    (supported at best).  ``more`` families join at the standard and deep budgets."""

    specs: tuple[Spec, ...]
    check: Check
    statement: str
    what: str
    more: tuple[Spec, ...] = ()

    @property
    def relations(self) -> tuple[Relation, ...]:
        return tuple(
            _instance_relation(s, self.check, f"{self.statement}@{s.key}", self.what) for s in self.specs + self.more
        )

    def describe(self) -> tuple[str, str]:
        more = f", {len(self.more)} more at the standard and deep budgets" if self.more else ""
        return (
            f"{self.what}: checked on {len(self.specs)} certified families{more} (the thesis's and the generator's)",
            "the excitation kernel's certificates of each family (exact rationals, certified bounds); instances only",
        )

    def evidence(self, ctx: Any) -> Iterator[Evidence]:
        specs = self.specs + (self.more if ctx.budget.scaled(0, 1, 1) else ())
        tags: set[str] = set()
        notes, failed = [], None
        for s in specs:
            fam = s.family()
            d = _decision(fam)
            kern = Kernel(fam, {(c.cls, c.holds): c for c in d.certificates.values()})
            ok, note, tr = check_safe(self.check, fam, d, kern)
            tags |= set(tr)
            notes.append(f"{s.label}: {note}")
            if ok is False:
                failed = s
                break
        trusts = tuple(KERNEL_TRUST[t] for t in sorted(tags) if t in KERNEL_TRUST) + (
            "certificates verified by oracles.excitation.kernel.Kernel; exact prefixes",
        )
        method = kernel_method(sorted(tags))
        if failed is not None:
            rel = ctx.guarded(_instance_relation(failed, self.check, f"{self.statement}@{failed.key}", self.what))
            w = witness_from(ctx.claim_id, rel, dict(failed.params), found_by="the excitation kernel on a family")
            yield Evidence(
                method,
                "fails" if w is not None else "inconclusive",
                f"{self.what} fails on {notes[-1]}",
                scope="instances",
                trusts=trusts,
                statement=self.statement,
                witness=w,
            )
            return
        yield Evidence(
            method,
            "holds",
            f"{self.what}: holds on {len(specs)} certified families ({'; '.join(notes)})",
            scope="instances",
            trusts=trusts,
            statement=self.statement,
            cases=len(specs),
        )


def check_safe(check: Check, fam: Family, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    try:
        return check(fam, d, kern)
    except UndecidableError as exc:
        return None, str(exc), frozenset()


def verified(kern: Any, d: Any, cls: str) -> tuple[Any, frozenset[str]] | None:
    """The decision's certificate of ``cls`` with its kernel trust, if the kernel accepts it."""
    c = d.certificates.get(cls)
    if c is None:
        return None
    v = kern.verify(c)
    return (c, frozenset(v.trust)) if v.ok else None


def horizon(ctx: Any) -> int:
    """Trajectory horizon of the budget: 10 steps (quick), 60 (standard), 120 (deep)."""
    return ctx.budget.scaled(10, 60, 120)


#: the regimes the strategies reach, for the evidence notes of claims about theorems
SEQ_REACH = (
    "prefixes in N^1..N^3: rank-one, zero and full-rank terms with weights 2^-40..2^40, one fixed direction (rank-deficient "
    "sums), directions turning toward each other (barely persistent sums)"
)
PE_REACH = (
    "prefixes inside Definition 7 (n = 1..3, windows N = n - 1..n + 3, cycles of spanning directions with weights "
    "2^-8..2^8 plus extra terms, alpha at the smallest certified window bound, halved or 1/1000 of it)"
)
BIP_REACH = (
    "BIP prefixes in N^1..N^3 (windows of 1-4 steps) with bounds alpha_m at a certified lower bound of lambda_min, half of "
    "it or 0 (Definition 10 allows 0); the terms as in the sequence strategy (rank-deficient, tiny and huge)"
)
