"""The proof kernel: verifies a certificate against a family, independently of the search.

A :class:`Certificate` states that a class holds (``holds = True``) or fails for a sequence, by a
named ``method`` with its ``data`` (the witnesses of the definition).  :class:`Kernel` re-derives
every claim of the data from the family itself -- the weights' bounds, the period sums, the
window lower bounds, the sums -- and accepts it only if the data establishes the entry.  Every
acceptance is quick-checked on an exact prefix (a failure there is a bug, reported, never a
verdict).  The deciders build certificates; only the kernel says whether they hold.

Methods (``cls``: the classes a method may prove or refute)
------------------------------------------------------------
Proofs:

``periodic-minorant`` (PE)
    ``N``, ``alpha``, ``terms``, ``mu``.  Terms with weights bounded below by ``c_t > 0`` and a
    periodic pattern: every window of ``N + 1`` steps holds ``B_t >= 1`` full periods of each
    (smooth: ``floor((N+1)/T_t)``; pulses at ``g m + s``: the consecutive pulses it must contain,
    by full cycles; a rotation alone: ``B = 1`` with ``A_{N+1}``), so its sum is
    ``>= min_t(B_t c_t) sum_t A_t >= min_t(B_t c_t) mu I`` -- decided exactly on the period sums.
``uniform-meop`` (PE)
    Proposition 7: a MEOP (nested ``meop``) whose BIP has windows of constant length ``L`` gives
    PE with ``N >= 2L - 1`` and ``alpha <=`` its infimum.
``spanning`` (GPE-1)
    ``terms`` with positive weights whose period sums add to ``>= mu I``, ``mu > 0``: the window
    from ``k`` to the end of the next full period of every term has a positive-definite sum.
``growing-windows`` (GPE-2)
    ``N_k = T (k + 1) - 1``, ``terms``, ``mu``, ``lower`` (a monomial sum in ``k``): the window
    ``[k, (T+1) k + T - 1]`` holds ``(k + 1) floor(T / T_t)`` periods of term ``t`` with weights
    at least ``l_t(ceil((T+1)/r) k + ceil((T-1)/r))``, so ``alpha_k = mu lower(k)`` when ``lower``
    is below each such bound (:func:`~oracles.excitation.series.le`); ``sum_k lower(k) = inf`` by
    comparison with a p-series.
``bip`` (WPE, MEOP, OP)
    ``bip``, ``terms``, ``mu``, ``lower`` (in ``m``), and for MEOP/OP ``inf``.  BIPs:
    ``{"kind": "uniform", "length": L}`` (``W_m = [Lm, Lm + L - 1]``),
    ``{"kind": "pulse-aligned", "term": i, "every": q}`` (``W_0 = [0, p(q) - 1]``,
    ``W_m = [p(qm), p(q(m+1)) - 1]``: exactly the pulses ``qm .. qm + q - 1``),
    ``{"kind": "dyadic", "of": BIP}`` (``V_j`` = the windows ``2^j - 1 .. 2^(j+1) - 2`` of the
    base BIP: the closed-form grouping of Theorem 12 / Corollary 4).  The base windows satisfy
    ``sum_{W_m} S >= mu lower(m) I``; a dyadic group sums to at least
    ``mu c (2 max(a, 1))^(-p)`` when ``lower >= c (m + a)^(-p)`` with ``0 <= p <= 1``.
``from-pe`` (MEOP), ``from-wpe`` (GPE-1, GPE-2, 7.15), ``via`` (any)
    Constructions and implications: the nested certificate (or the file's certificate of the
    class named by ``via``) is verified, then the implication of
    :mod:`oracles.excitation.definitions` applies.

Refutations:

``summable-direction`` (PE, WPE, MEOP, OP, 7.15)
    ``x``, ``bound``: ``sum_k x^T S_k x <= bound``, so ``lambda_min(sum_{k<=n} S_k) <= bound/|x|^2``
    for all ``n``: (7.15) fails, hence WPE (Theorem 11), MEOP (Theorem 12) and PE.
``weighted-summable-direction`` (and every class above GPE-2)
    ``x``, ``bound >= sum_k (k + 1) x^T S_k x``: any GPE-2 data has
    ``alpha_k <= lambda_min(window_k) <= sum_{i >= k} x^T S_i x / |x|^2``, whose sum over ``k``
    is at most ``bound / |x|^2 < inf``.
``annihilated-direction`` (all)
    ``x``, ``from``: ``x^T S_k x = 0`` for every ``k >= from``, so no window starting there is
    positive definite: GPE-1 fails.
``vanishing-direction`` (PE)
    ``x``, optional ``window`` (a closed form ``j(N, alpha)``) and ``samples`` ``[N, alpha, j]``:
    every term's share of ``x^T S_k x`` vanishes along windows (:func:`analysis.vanishing`), so for
    every ``N`` and ``alpha`` some window ``j..j+N`` has ``x^T (sum S) x < alpha |x|^2``; the
    samples and the closed form are checked exactly at the stated (and a fixed grid of) points.

Trust tags: ``symbolic`` (exact decisions on closed forms: normal forms, Sturm sequences, sympy),
``exact-period`` (exact rational arithmetic on a period's matrices), ``exact`` (exact arithmetic
on explicit windows), ``arb`` (Arb enclosures: sums, irrational constants), ``implication`` (a
result of the thesis, checked by hand, see :mod:`oracles.excitation.definitions`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint

from oracles.excitation import analysis as AN
from oracles.excitation import definitions as D
from oracles.excitation import grammar as G
from oracles.excitation import linalg as L
from oracles.excitation import series as SR
from oracles.excitation.sequences import ExcitationFormatError, Family
from oracles.numerics.backends import parse_exact

__all__ = [
    "Certificate",
    "Entry",
    "Verdict",
    "Kernel",
    "METHODS",
    "TRUSTS",
    "bip_windows",
    "bip_start_text",
    "QUICK_WINDOWS",
    "divergence_text",
]

TRUSTS = ("symbolic", "exact-period", "exact", "arb", "implication")

#: method -> (classes it proves, classes it refutes)
METHODS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "periodic-minorant": (("PE",), ()),
    "uniform-meop": (("PE",), ()),
    "spanning": (("GPE-1",), ()),
    "growing-windows": (("GPE-2",), ()),
    "bip": (("WPE", "MEOP", "OP"), ()),
    "from-pe": (("MEOP", "OP", "WPE"), ()),
    "from-wpe": (("GPE-1", "GPE-2", "7.15"), ()),
    "via": (D.CLASSES, D.CLASSES),
    "summable-direction": ((), ("PE", "WPE", "MEOP", "OP", "7.15")),
    "weighted-summable-direction": ((), ("PE", "WPE", "MEOP", "OP", "7.15", "GPE-2")),
    "annihilated-direction": ((), D.CLASSES),
    "vanishing-direction": ((), ("PE",)),
}

#: largest window end a refutation's sample is checked at (exactly; the proof is the limits)
SAMPLE_HORIZON = 20_000

#: deepest nesting of certificates (from-wpe, uniform-meop, ...) the kernel follows
MAX_NESTING = 8

#: number of windows quick-checked exactly
QUICK_WINDOWS = 12
_QUICK_LEN = 400  # longest exact prefix the quick checks build


@dataclass
class Entry:
    """One checked entry: ``side`` is ``"has"``, ``"lacks"`` or a section name."""

    side: str
    cls: str
    ok: bool
    reason: str
    trust: tuple[str, ...] = ()
    details: list[str] = field(default_factory=list)

    def line(self) -> str:
        status = "established" if self.ok else "NOT established"
        tr = f" [{', '.join(self.trust)}]" if self.trust else ""
        why = "" if self.ok else f": {self.reason}"
        return f"  {self.side:<5} {self.cls:<6} {status}{tr}{why}"


@dataclass(frozen=True)
class Certificate:
    """A claim that ``cls`` holds (or fails) for a sequence, by ``method`` with its ``data``.

    ``trust`` is what the certificate says it rests on; the kernel recomputes it and refuses a
    certificate that misstates it.
    """

    cls: str
    holds: bool
    method: str
    data: dict[str, Any]
    trust: tuple[str, ...] = ()
    note: str = ""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"class": self.cls, "holds": self.holds, "method": self.method}
        out["trust"] = list(self.trust)
        if self.note:
            out["note"] = self.note
        out["data"] = self.data
        return out

    @staticmethod
    def from_json(obj: Any, path: str) -> Certificate:
        if not isinstance(obj, dict):
            raise ExcitationFormatError(path, "expected a certificate object")
        extra = set(obj) - {"class", "holds", "method", "trust", "note", "data"}
        if extra:
            raise ExcitationFormatError(path, f"unknown field(s) {', '.join(sorted(extra))}")
        for k in ("class", "holds", "method", "data"):
            if k not in obj:
                raise ExcitationFormatError(path, f"missing field {k}")
        cls, holds, method = obj["class"], obj["holds"], obj["method"]
        if cls not in D.CLASSES:
            raise ExcitationFormatError(f"{path}.class", f"unknown class {cls!r} (one of {', '.join(D.CLASSES)})")
        if not isinstance(holds, bool):
            raise ExcitationFormatError(f"{path}.holds", "expected true or false")
        if method not in METHODS:
            raise ExcitationFormatError(f"{path}.method", f"unknown method {method!r}")
        trust = obj.get("trust", [])
        if not isinstance(trust, list) or any(t not in TRUSTS for t in trust):
            raise ExcitationFormatError(f"{path}.trust", f"expected a list of {', '.join(TRUSTS)}")
        if not isinstance(obj["data"], dict):
            raise ExcitationFormatError(f"{path}.data", "expected an object")
        note = obj.get("note", "")
        if not isinstance(note, str):
            raise ExcitationFormatError(f"{path}.note", "expected a text")
        return Certificate(cls, holds, method, obj["data"], tuple(trust), note)


@dataclass
class Verdict:
    """The kernel's decision on one certificate: ``ok`` with the ``trust`` it rests on, or the reason
    it does not establish its entry."""

    ok: bool
    reason: str
    trust: frozenset[str] = frozenset()
    details: list[str] = field(default_factory=list)


class _Fail(Exception):
    """A certificate whose (well-formed) data does not establish its entry."""


# -- data readers: malformed data is a format error (exit 2) --------------------------------------------
def _get(d: dict[str, Any], key: str, path: str) -> Any:
    if key not in d:
        raise ExcitationFormatError(f"{path}.{key}", "missing")
    return d[key]


def _frac(d: dict[str, Any], key: str, path: str) -> Fraction:
    v = _get(d, key, path)
    if isinstance(v, bool):
        raise ExcitationFormatError(f"{path}.{key}", "expected a number")
    try:
        q = parse_exact(v)
    except ValueError as exc:
        raise ExcitationFormatError(f"{path}.{key}", str(exc)) from None
    if max(q.numerator.bit_length(), q.denominator.bit_length()) > 4000:
        raise ExcitationFormatError(f"{path}.{key}", "number too large")
    return q


def _int(d: dict[str, Any], key: str, path: str, lo: int = 0, hi: int = 10**6) -> int:
    v = _get(d, key, path)
    if not isinstance(v, int) or isinstance(v, bool) or not (lo <= v <= hi):
        raise ExcitationFormatError(f"{path}.{key}", f"expected an integer in {lo}..{hi}")
    return v


def _vec(d: dict[str, Any], key: str, path: str, n: int) -> tuple[Fraction, ...]:
    v = _get(d, key, path)
    if n == 1 and not isinstance(v, list):
        v = [v]
    if not isinstance(v, list) or len(v) != n:
        raise ExcitationFormatError(f"{path}.{key}", f"expected a vector of {n} numbers")
    try:
        x = L.qvec(v)
    except ValueError as exc:
        raise ExcitationFormatError(f"{path}.{key}", str(exc)) from None
    return x


def _monosum(d: dict[str, Any], key: str, path: str) -> SR.MonoSum:
    try:
        return SR.MonoSum.from_json(_get(d, key, path))
    except ValueError as exc:
        raise ExcitationFormatError(f"{path}.{key}", str(exc)) from None


def _terms(d: dict[str, Any], path: str, f: Family) -> list[AN.TermInfo]:
    v = _get(d, "terms", path)
    if not isinstance(v, list) or not v or any(not isinstance(i, int) or isinstance(i, bool) for i in v):
        raise ExcitationFormatError(f"{path}.terms", "expected a nonempty list of term indices")
    if len(set(v)) != len(v) or any(not (0 <= i < len(f.terms)) for i in v):
        raise ExcitationFormatError(f"{path}.terms", f"term indices must be distinct, in 0..{len(f.terms) - 1}")
    info = AN.term_info(f)
    return [info[i] for i in v]


def _q(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


# -- BIPs ---------------------------------------------------------------------------------------------
def _bip(d: Any, path: str, f: Family, depth: int = 0) -> dict[str, Any]:
    if not isinstance(d, dict) or "kind" not in d:
        raise ExcitationFormatError(path, "expected a BIP object with a kind")
    k = d["kind"]
    if k == "uniform":
        if set(d) - {"kind", "length", "start"}:
            raise ExcitationFormatError(path, "a uniform BIP has kind, length (and start)")
        return {"kind": k, "length": _int(d, "length", path, 1, 10**5)}
    if k == "pulse-aligned":
        if set(d) - {"kind", "term", "every", "start"}:
            raise ExcitationFormatError(path, "a pulse-aligned BIP has kind, term, every (and start)")
        t = _int(d, "term", path, 0, len(f.terms) - 1)
        if f.terms[t].kind != "pulse":
            raise ExcitationFormatError(f"{path}.term", "not a pulse term")
        return {"kind": k, "term": t, "every": _int(d, "every", path, 1, 10**4)}
    if k == "dyadic":
        if depth > 0:
            raise ExcitationFormatError(path, "a dyadic grouping of a dyadic grouping is not supported")
        if set(d) - {"kind", "of", "start"}:
            raise ExcitationFormatError(path, "a dyadic BIP has kind, of (and start)")
        return {"kind": k, "of": _bip(_get(d, "of", path), f"{path}.of", f, depth + 1)}
    raise ExcitationFormatError(f"{path}.kind", f"unknown BIP kind {k!r} (uniform, pulse-aligned, dyadic)")


def _bip_start(bip: dict[str, Any], f: Family, m: int) -> int:
    if bip["kind"] == "uniform":
        return bip["length"] * m
    if bip["kind"] == "pulse-aligned":
        return 0 if m == 0 else f.terms[bip["term"]].position(bip["every"] * m)
    return _bip_start(bip["of"], f, 2**m - 1)


def bip_windows(bip: dict[str, Any], f: Family, count: int, *, limit: int = 10**7) -> list[tuple[int, int]]:
    """The first ``count`` windows ``(min, max)`` of a BIP (stopping before ``limit``)."""
    out = []
    for m in range(count):
        a, b = _bip_start(bip, f, m), _bip_start(bip, f, m + 1) - 1
        if b >= limit:
            break
        out.append((a, b))
    return out


def bip_start_text(bip: dict[str, Any], f: Family) -> str:
    """The closed form of the window starts ``min W_m``."""
    if bip["kind"] == "uniform":
        return f"{bip['length']}*m"
    if bip["kind"] == "pulse-aligned":
        t = f.terms[bip["term"]]
        assert t.at is not None
        q = bip["every"]
        e = t.at if q == 1 else _subst(t.at, "m", G.const(q) * G.var("m"))
        return f"{G.unparse(e)} for m >= 1, 0 for m = 0"
    base = bip["of"]
    if base["kind"] == "uniform":
        return f"{base['length']}*(2^m - 1)"
    t = f.terms[base["term"]]
    assert t.at is not None
    two_m = G.Bin("^", G.const(2), G.var("m")) - G.const(1)
    e = _subst(t.at, "m", two_m if base["every"] == 1 else G.const(base["every"]) * two_m)
    return f"{G.unparse(e)} for m >= 1, 0 for m = 0"


def _subst(e: G.Expr, name: str, by: G.Expr) -> G.Expr:
    if isinstance(e, G.Var):
        return by if e.name == name else e
    if isinstance(e, G.Num):
        return e
    if isinstance(e, G.Neg):
        return G.Neg(_subst(e.arg, name, by))
    if isinstance(e, G.Bin):
        return G.Bin(e.op, _subst(e.left, name, by), _subst(e.right, name, by))
    if isinstance(e, G.Call):
        return G.Call(e.name, tuple(_subst(a, name, by) for a in e.args))
    raise TypeError(e)


# -- the kernel ---------------------------------------------------------------------------------------
class Kernel:
    """Verifies certificates for one family; ``certs`` are the file's other certificates (for ``via``).

    Use :meth:`verify`; malformed data raises :class:`ExcitationFormatError`.
    """

    def __init__(self, family: Family, certs: dict[tuple[str, bool], Certificate] | None = None):
        self.f = family
        self.certs = dict(certs or {})
        self._memo: dict[tuple[str, bool], Verdict] = {}
        self._active: set[tuple[str, bool]] = set()
        self._cum: list[Any] | None = None
        self._depth = 0

    # exact prefix and windows -------------------------------------------------------------------------
    def _cumsum(self, upto: int) -> list[Any]:
        if self._cum is None or len(self._cum) < upto + 1:
            K = max(upto, 64)
            pre = self.f.prefix(K)
            cum = [L.zeros(self.f.n)]
            for M in pre.mats:
                cum.append(_add(cum[-1], M))
            self._cum = cum
        return self._cum

    def window(self, a: int, b: int) -> Any:
        """``sum_{i=a}^b S_i`` exactly (Arb for irrational weights)."""
        if b < _QUICK_LEN:
            cum = self._cumsum(b + 1)
            return _sub(cum[b + 1], cum[a])
        out: Any = L.zeros(self.f.n)
        for i in range(a, b + 1):
            out = _add(out, self.f.S(i))
        return out

    # entry point -------------------------------------------------------------------------------------
    def verify(self, cert: Certificate, path: str = "certificate") -> Verdict:
        """Decide whether ``cert`` establishes its entry (see the module docstring)."""
        key = (cert.cls, cert.holds)
        try:
            if not D.applicable(cert.cls, self.f.n):
                raise _Fail(f"{cert.cls} (Definition 11) is defined for scalar sequences only; here n = {self.f.n}")
            proves, refutes = METHODS[cert.method]
            if cert.holds and cert.cls not in proves:
                raise _Fail(f"method {cert.method} does not prove {cert.cls}")
            if not cert.holds and cert.cls not in refutes:
                raise _Fail(f"method {cert.method} does not refute {cert.cls}")
            if key in self._active and cert.method == "via":
                raise _Fail("circular 'via' certificates")
            if self._depth >= MAX_NESTING:
                raise ExcitationFormatError(path, f"certificates nested deeper than {MAX_NESTING}")
            self._active.add(key)
            self._depth += 1
            try:
                trust, details = getattr(self, "_m_" + cert.method.replace("-", "_"))(cert, path)
            finally:
                self._active.discard(key)
                self._depth -= 1
        except _Fail as exc:
            return Verdict(False, str(exc))
        except ExcitationFormatError:
            raise
        except (ArithmeticError, ValueError, G.GrammarError) as exc:
            # evaluating the sequence failed (a weight negative or beyond the bit limit far out, a
            # comparison undecidable): the certificate is not established
            return Verdict(False, f"evaluating the sequence failed: {type(exc).__name__}: {exc}")
        trust = frozenset(trust)
        if cert.trust and frozenset(cert.trust) != trust:
            return Verdict(
                False,
                f"the certificate states trust {sorted(cert.trust)}, but the check rests on {sorted(trust)}",
                trust,
                details,
            )
        return Verdict(True, "established", trust, details)

    def _nested(
        self, cert: Certificate, key: str, path: str, cls: tuple[str, ...], holds: bool
    ) -> tuple[Certificate, Verdict]:
        inner = Certificate.from_json(_get(cert.data, key, path), f"{path}.{key}")
        if inner.cls not in cls or inner.holds != holds:
            raise _Fail(f"the nested certificate must {'prove' if holds else 'refute'} {' or '.join(cls)}")
        v = self.verify(inner, f"{path}.{key}")
        if not v.ok:
            raise _Fail(f"nested {inner.cls} certificate: {v.reason}")
        return inner, v

    # proofs --------------------------------------------------------------------------------------------
    def _m_periodic_minorant(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        d, f = cert.data, self.f
        p = f"{path}.data"
        N = _int(d, "N", p, 0, 10**5)
        alpha, mu = _frac(d, "alpha", p), _frac(d, "mu", p)
        infos = _terms(d, p, f)
        if alpha <= 0 or mu <= 0:
            raise _Fail("alpha and mu must be positive")
        trust = {"symbolic", "exact-period"}
        details = []
        rot = [i for i in infos if i.term.pattern is not None and i.term.pattern.kind == "rotation"]
        if rot and len(infos) > 1:
            raise _Fail("a rotation term is used alone")
        A = L.zeros(f.n)
        caps = []
        for info in infos:
            t = info.term
            if t.kind == "initial" or t.pattern is None or t.pattern.kind == "direction":
                raise _Fail(f"term {info.index}: not a periodic term")
            if info.lower is None:
                raise _Fail(f"term {info.index}: its weight has no proved bounds")
            c = info.lower.inf_lower()
            if c is None or c <= 0:
                raise _Fail(f"term {info.index}: its weight is not bounded below by a positive constant")
            if t.pattern.kind == "rotation":
                B = 1
                A = t.pattern.rotation_block(N + 1)
            elif t.kind == "smooth":
                assert info.period is not None and info.block is not None
                B = (N + 1) // info.period
                A = L.add(A, info.block)
            else:
                if info.degree != 1:
                    raise _Fail(f"term {info.index}: pulses at positions of degree {info.degree} have unbounded gaps")
                s, g = int(t.positions[0]), int(t.positions[1])
                cnt = min((N + 1) // g, ((N - s) // g + 1) if N >= s else 0)
                assert info.period is not None and info.block is not None
                B = cnt // info.period
                A = L.add(A, info.block)
            if B < 1:
                raise _Fail(f"term {info.index}: a window of N + 1 = {N + 1} steps need not hold a full period")
            caps.append(B * c)
            details.append(f"term {info.index}: {B} full period(s) per window, weight >= {c}")
        if not L.loewner_ge(A, mu):
            raise _Fail(f"the period sums do not reach mu I with mu = {mu}")
        if alpha > mu * min(caps):
            raise _Fail(f"alpha = {alpha} exceeds mu min_t(B_t c_t) = {mu * min(caps)}")
        for j in range(QUICK_WINDOWS):
            if j + N < _QUICK_LEN:
                self._quick(self.window(j, j + N), alpha, f"window {j}..{j + N}")
        return trust, details

    def _m_uniform_meop(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        p = f"{path}.data"
        N = _int(cert.data, "N", p, 0, 10**6)
        alpha = _frac(cert.data, "alpha", p)
        inner, v = self._nested(cert, "meop", p, ("MEOP", "OP"), True)
        if inner.method != "bip":
            raise _Fail("Proposition 7 needs a MEOP given by its BIP")
        bip = _bip(_get(inner.data, "bip", f"{p}.meop.data"), f"{p}.meop.data.bip", self.f)
        if bip["kind"] != "uniform":
            raise _Fail("Proposition 7 needs a BIP of constant-length windows")
        Lw = bip["length"]
        inf = _frac(inner.data, "inf", f"{p}.meop.data")
        if N < 2 * Lw - 1:
            raise _Fail(f"N = {N} < 2L - 1 = {2 * Lw - 1}: a window of N + 1 steps need not contain a whole W_m")
        if not (0 < alpha <= inf):
            raise _Fail(f"alpha = {alpha} must be in (0, inf g] = (0, {inf}]")
        for j in range(QUICK_WINDOWS):
            if j + N < _QUICK_LEN:
                self._quick(self.window(j, j + N), alpha, f"window {j}..{j + N}")
        return set(v.trust) | {"implication"}, [f"Proposition 7: windows of {N + 1} steps contain some W_m"]

    def _m_spanning(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        d, f = cert.data, self.f
        p = f"{path}.data"
        infos = _terms(d, p, f)
        mu = _frac(d, "mu", p)
        if mu <= 0:
            raise _Fail("mu must be positive")
        A = L.zeros(f.n)
        rot = [i for i in infos if i.term.pattern is not None and i.term.pattern.kind == "rotation"]
        if rot and len(infos) > 1:
            raise _Fail("a rotation term is used alone")
        for info in infos:
            t = info.term
            if t.kind == "initial" or t.pattern is None or t.pattern.kind == "direction":
                raise _Fail(f"term {info.index}: not a periodic term")
            if not info.positive:
                raise _Fail(f"term {info.index}: its weight is not proved positive")
            if t.pattern.kind == "rotation":
                A = t.pattern.rotation_block(f.n)
            else:
                assert info.block is not None
                A = L.add(A, info.block)
        if not L.loewner_ge(A, mu):
            raise _Fail(f"the period sums do not reach mu I with mu = {mu}")
        for k in range(QUICK_WINDOWS):
            e = self._span_end(infos, k)
            if e >= _QUICK_LEN:
                break
            W = self.window(k, e)
            ok = L.is_pd(W) if not isinstance(W, flint.arb_mat) else L.arb_ge(W, 0)
            if ok is False:
                raise _Fail(f"quick check failed: the window {k}..{e} is not positive definite (a kernel bug)")
        return {"symbolic", "exact-period"}, ["every window reaching a full period of each term is positive definite"]

    def _span_end(self, infos: list[AN.TermInfo], k: int) -> int:
        e = k
        for info in infos:
            t = info.term
            assert t.pattern is not None
            T = info.period if t.pattern.kind != "rotation" else self.f.n
            assert T is not None
            if t.kind == "smooth":
                e = max(e, k + T - 1)
            else:
                m = 0
                while t.position(m) < k:
                    m += 1
                e = max(e, t.position(m + T - 1))
        return e

    def _window_bounds(self, infos: list[AN.TermInfo], length: int, path: str) -> tuple[L.QMat, list[SR.MonoSum]]:
        """Period-sum total and, per term, the lower bound ``G_t(m)`` of its share of window ``m``
        of a uniform BIP of windows of ``length`` steps."""
        f = self.f
        A = L.zeros(f.n)
        out = []
        rot = [i for i in infos if i.term.pattern is not None and i.term.pattern.kind == "rotation"]
        if rot and len(infos) > 1:
            raise _Fail("a rotation term is used alone")
        for info in infos:
            t = info.term
            if t.kind != "smooth" or t.pattern is None or t.pattern.kind == "direction":
                raise _Fail(f"term {info.index}: a uniform BIP uses smooth periodic terms")
            if info.lower is None or info.lower.is_zero:
                raise _Fail(f"term {info.index}: its weight has no positive monomial lower bound")
            r = t.repeat
            al, be = -(-length // r), -(-(length - 1) // r)
            if t.pattern.kind == "rotation":
                A = t.pattern.rotation_block(length)
                blocks = 1
            else:
                assert info.period is not None and info.block is not None
                blocks = length // info.period
                A = L.add(A, info.block)
            if blocks < 1:
                raise _Fail(f"term {info.index}: a window of {length} steps holds no full period")
            out.append(info.lower.subst(al, be).scale(blocks))
        return A, out

    def _m_growing_windows(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        d, f = cert.data, self.f
        p = f"{path}.data"
        infos = _terms(d, p, f)
        T = _int(d, "T", p, 1, 10**4)
        mu = _frac(d, "mu", p)
        lower = _monosum(d, "lower", p)
        if mu <= 0:
            raise _Fail("mu must be positive")
        A = L.zeros(f.n)
        details = []
        for info in infos:
            t = info.term
            if t.kind != "smooth" or t.pattern is None or t.pattern.kind not in ("fixed", "cycle"):
                raise _Fail(f"term {info.index}: growing windows use smooth fixed/cycle terms")
            if info.lower is None or info.lower.is_zero:
                raise _Fail(f"term {info.index}: its weight has no positive monomial lower bound")
            assert info.period is not None and info.block is not None
            if T < info.period:
                raise _Fail(f"T = {T} is shorter than the period {info.period} of term {info.index}")
            r = t.repeat
            G_t = (
                info.lower.subst(-(-(T + 1) // r), -(-(T - 1) // r))
                .times_linear(1, upper=False)
                .scale(T // info.period)
            )
            ok, rule = SR.le(lower, G_t)
            if not ok:
                raise _Fail(f"lower = {lower.text()} is not proved below term {info.index}'s bound {G_t.text()}")
            details.append(f"term {info.index}: (k+1) periods, bound {G_t.text()} ({rule})")
            A = L.add(A, info.block)
        if not L.loewner_ge(A, mu):
            raise _Fail(f"the period sums do not reach mu I with mu = {mu}")
        _check_stated(d, "N_k", f"{T}*(k + 1) - 1" if T > 1 else "k", p)
        div = divergence_text(lower, "k")
        if div is None:
            raise _Fail(f"sum_k lower(k) converges for lower = {lower.text()}")
        _check_stated(d, "divergence", div, p)
        details.append(div)
        for k in range(QUICK_WINDOWS):
            e = (T + 1) * k + T - 1
            if e >= _QUICK_LEN:
                break
            self._quick(self.window(k, e), ("arb", mu, lower, k), f"window {k}..{e}")
        return {"symbolic", "exact-period", "arb"}, details

    def _bip_lower_bounds(
        self, bip: dict[str, Any], infos: list[AN.TermInfo], path: str
    ) -> tuple[L.QMat, list[SR.MonoSum]]:
        if bip["kind"] == "uniform":
            return self._window_bounds(infos, bip["length"], path)
        if bip["kind"] == "pulse-aligned":
            if len(infos) != 1 or infos[0].index != bip["term"]:
                raise _Fail("a pulse-aligned BIP uses its own pulse term alone")
            info = infos[0]
            t = info.term
            if t.pattern is None or t.pattern.kind not in ("fixed", "cycle"):
                raise _Fail(f"term {info.index}: a pulse-aligned BIP needs a fixed/cycle pattern")
            if info.lower is None or info.lower.is_zero:
                raise _Fail(f"term {info.index}: its weight has no positive monomial lower bound")
            q = bip["every"]
            assert info.period is not None and info.block is not None
            if q % info.period:
                raise _Fail(f"every = {q} is not a multiple of the pattern's period {info.period}")
            return info.block, [info.lower.subst(q, q - 1).scale(q // info.period)]
        raise _Fail("unreachable")

    def _m_bip(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        d, f = cert.data, self.f
        p = f"{path}.data"
        bip = _bip(_get(d, "bip", p), f"{p}.bip", f)
        infos = _terms(d, p, f)
        mu = _frac(d, "mu", p)
        lower = _monosum(d, "lower", p)
        if mu <= 0:
            raise _Fail("mu must be positive")
        _check_stated(d["bip"], "start", bip_start_text(bip, f), f"{p}.bip")
        base = bip["of"] if bip["kind"] == "dyadic" else bip
        A, bounds = self._bip_lower_bounds(base, infos, p)
        if not L.loewner_ge(A, mu):
            raise _Fail(f"the period sums do not reach mu I with mu = {mu}")
        details = [f"BIP: min W_m = {bip_start_text(bip, f)}"]
        for info, G_t in zip(infos, bounds):
            ok, rule = SR.le(lower, G_t)
            if not ok:
                raise _Fail(f"lower = {lower.text('m')} is not proved below term {info.index}'s bound {G_t.text('m')}")
            details.append(f"term {info.index}: sum over W_m >= {G_t.text('m')} x period sum ({rule})")
        trust = {"symbolic", "exact-period", "arb"}
        need_inf = cert.cls in ("MEOP", "OP") or bip["kind"] == "dyadic"
        inf = None
        if need_inf:
            inf = _frac(d, "inf", p)
            if inf <= 0:
                raise _Fail("inf must be positive")
            if bip["kind"] == "dyadic":
                floor_ = _dyadic_floor(lower)
                if floor_ is None:
                    raise _Fail(
                        f"lower = {lower.text()} has no monomial c (m+a)^(-p) with p <= 1 for the dyadic grouping"
                    )
                bound = mu * floor_
                details.append(f"dyadic groups: sum of lower over a group >= {float(floor_):.6g}")
            else:
                c = lower.inf_lower()
                if c is None:
                    raise _Fail(f"lower = {lower.text()} is not bounded below by a positive constant")
                bound = mu * c
            if inf > bound:
                raise _Fail(f"inf = {inf} exceeds the proved bound {bound}")
            details.append(f"inf_m g_m >= {inf}")
        if not need_inf:
            div = divergence_text(lower, "m")
            if div is None:
                raise _Fail(f"sum_m lower(m) converges for lower = {lower.text('m')}")
            _check_stated(d, "divergence", div, p)
            details.append(div)
        # quick check on the first windows
        for m, (a, b) in enumerate(bip_windows(bip, f, QUICK_WINDOWS, limit=_QUICK_LEN)):
            want: Any = inf if (bip["kind"] == "dyadic" or cert.cls in ("MEOP", "OP")) else ("arb", mu, lower, m)
            self._quick(self.window(a, b), want, f"window W_{m} = {a}..{b}")
        return trust, details

    def _m_from_pe(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        p = f"{path}.data"
        inner, v = self._nested(cert, "pe", p, ("PE",), True)
        N = _int(inner.data, "N", f"{p}.pe.data", 0, 10**6) if "N" in inner.data else None
        alpha = _frac(inner.data, "alpha", f"{p}.pe.data") if "alpha" in inner.data else None
        if N is None or alpha is None:
            raise _Fail("the nested PE certificate must state N and alpha")
        bip = _bip(_get(cert.data, "bip", p), f"{p}.bip", self.f)
        if bip != {"kind": "uniform", "length": N + 1}:
            raise _Fail(f"the BIP must be the windows of length N + 1 = {N + 1}")
        inf = _frac(cert.data, "inf", p)
        if not (0 < inf <= alpha):
            raise _Fail(f"inf = {inf} must be in (0, alpha] = (0, {alpha}]")
        return set(v.trust) | {"implication"}, [f"Proposition 7 / PE => WPE: W_m = [{N + 1}m, {N + 1}m + {N}]"]

    def _m_from_wpe(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        p = f"{path}.data"
        inner, v = self._nested(cert, "wpe", p, ("WPE", "MEOP", "OP"), True)
        if cert.cls == "7.15":
            why = "Theorem 11, sufficiency: lambda_min(sum_{k<=n} S_k) >= sum of alpha over the windows inside 0..n"
        else:
            why = (
                "N_k = max W_{j(k)+1} - k for k in W_{j(k)}: alpha_k = alpha_{j(k)+1} > 0 and "
                "sum_k alpha_k >= sum_j alpha_{j+1} = inf"
            )
        return set(v.trust) | {"implication"}, [why]

    def _m_via(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        other = _get(cert.data, "via", f"{path}.data")
        if other not in D.CLASSES:
            raise ExcitationFormatError(f"{path}.data.via", f"unknown class {other!r}")
        if other == cert.cls:
            raise _Fail("a class cannot be established via itself")
        if cert.holds and not D.implies(other, cert.cls):
            raise _Fail(f"{other} does not imply {cert.cls}")
        if not cert.holds and not D.implies(cert.cls, other):
            raise _Fail(f"{cert.cls} does not imply {other}, so lacking {other} says nothing about {cert.cls}")
        if not D.applicable(other, self.f.n):
            raise _Fail(f"{other} does not apply for n = {self.f.n}")
        key = (other, cert.holds)
        if key not in self.certs:
            raise _Fail(f"the file has no certificate that {other} {'holds' if cert.holds else 'fails'}")
        if key in self._active:
            raise _Fail("circular 'via' certificates")
        if key not in self._memo:
            self._memo[key] = self.verify(self.certs[key], f"certificates.{other}")
        v = self._memo[key]
        if not v.ok:
            raise _Fail(f"{other}: {v.reason}")
        why = D.implication_reason(other, cert.cls) if cert.holds else D.implication_reason(cert.cls, other)
        return set(v.trust) | {"implication"}, [why]

    # refutations -------------------------------------------------------------------------------------
    def _m_summable_direction(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        return self._summable(cert, path, weighted=False)

    def _m_weighted_summable_direction(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        return self._summable(cert, path, weighted=True)

    def _summable(self, cert: Certificate, path: str, *, weighted: bool) -> tuple[set[str], list[str]]:
        p = f"{path}.data"
        x = _vec(cert.data, "x", p, self.f.n)
        bound = _frac(cert.data, "bound", p)
        if not any(x):
            raise _Fail("x must be nonzero")
        B, notes = AN.direction_sum(self.f, x, weighted=weighted)
        if B is None:
            raise _Fail("; ".join(n for n in notes if "not" in n or "no " in n) or "not summable")
        if bound < B:
            raise _Fail(f"bound = {bound} is below the proved bound {float(B):.6g} of the sum")
        # quick check: partial sums of the prefix
        cum = self._cumsum(_QUICK_LEN)
        if weighted:
            part: Any = Fraction(0)
            for k in range(100):
                part = _acc(part, _quad(self.window(k, k), x), k + 1)
        else:
            part = _quad(cum[_QUICK_LEN], x)
        if _gt(part, bound):
            raise _Fail(f"quick check failed: a partial sum {float(part):.6g} exceeds bound = {bound} (a kernel bug)")
        trust = {"exact-period", "symbolic"} | ({"arb"} if any("Arb" in n for n in notes) else set())
        trust |= {"exact"} if any("initial" in n for n in notes) else set()
        what = "sum_k (k+1) x^T S_k x" if weighted else "sum_k x^T S_k x"
        return trust, notes + [f"{what} <= {float(bound):.6g} with x = ({', '.join(_q(v) for v in x)})"]

    def _m_annihilated_direction(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        p = f"{path}.data"
        x = _vec(cert.data, "x", p, self.f.n)
        K = _int(cert.data, "from", p, 0, 10**4)
        if not any(x):
            raise _Fail("x must be nonzero")
        trust = {"exact-period"}
        details = []
        for info, qb in zip(AN.term_info(self.f), AN.quad_bounds(self.f, x)):
            t = info.term
            if t.kind == "initial":
                if len(t.values) > K and any(v != 0 for v in qb.values[K:]):
                    raise _Fail(f"term {info.index}: x^T S_k x != 0 at some k >= {K}")
                continue
            if not qb.zero:
                raise _Fail(f"term {info.index}: its share of x^T S_k x is not identically zero")
            if "sympy" in qb.how:
                trust.add("symbolic")
            details.append(f"term {info.index}: {qb.how}")
        for k in range(K, K + QUICK_WINDOWS):
            if _quad(self.window(k, k), x) != 0:
                raise _Fail(f"quick check failed: x^T S_{k} x != 0 (a kernel bug)")
        details.append(f"for k >= {K}, x^T (sum of any window from k) x = 0: no such window is positive definite")
        return trust, details

    def _m_vanishing_direction(self, cert: Certificate, path: str) -> tuple[set[str], list[str]]:
        p = f"{path}.data"
        x = _vec(cert.data, "x", p, self.f.n)
        if not any(x):
            raise _Fail("x must be nonzero")
        ok, notes = AN.vanishing(self.f, x)
        if not ok:
            raise _Fail("; ".join(n for n in notes if "not" in n))
        nx = sum((v * v for v in x), Fraction(0))
        samples = cert.data.get("samples", [])
        if not isinstance(samples, list) or len(samples) > 16:
            raise ExcitationFormatError(f"{p}.samples", "expected a list of at most 16 [N, alpha, j]")
        pts: list[tuple[int, Fraction, int, str]] = []
        for i, s in enumerate(samples):
            if not isinstance(s, list) or len(s) != 3:
                raise ExcitationFormatError(f"{p}.samples[{i}]", "expected [N, alpha, j]")
            try:
                N, a, j = int(s[0]), parse_exact(s[1]), int(s[2])
            except (TypeError, ValueError):
                raise ExcitationFormatError(f"{p}.samples[{i}]", "expected [N, alpha, j]") from None
            if isinstance(s[0], bool) or isinstance(s[2], bool) or not (0 <= N <= 1000 and 0 <= j <= 10**7 and a > 0):
                raise ExcitationFormatError(f"{p}.samples[{i}]", "N in 0..1000, j in 0..10^7, alpha > 0")
            pts.append((N, a, j, f"sample {i}"))
        win = cert.data.get("window")
        if win is not None:
            try:
                je = G.parse(win, variables=("N", "alpha"))
            except (G.GrammarError, TypeError) as exc:
                raise ExcitationFormatError(f"{p}.window", str(exc)) from None
            for N in (0, 1, 3):
                for a in (Fraction(1), Fraction(1, 4), Fraction(1, 16)):
                    try:
                        jv = G.evaluate_number(je, {"N": N, "alpha": a})
                    except (G.NotRational, ZeroDivisionError, G.GrammarError):
                        jv = None
                    if jv is None or jv.denominator != 1 or jv < 0:
                        raise _Fail(f"window j(N, alpha) is not a nonnegative integer at N = {N}, alpha = {a}")
                    if jv <= SAMPLE_HORIZON:
                        pts.append((N, a, int(jv), f"j(N, alpha) at N = {N}, alpha = {a}"))
        trust = {"exact-period", "symbolic"}
        for N, a, j, what in pts:
            if j + N > SAMPLE_HORIZON:
                continue  # beyond the horizon of exact checks; the limits above prove the refutation
            W = self.window(j, j + N)
            v = _quad(W, x)
            if isinstance(v, Fraction):
                if not v < a * nx:
                    raise _Fail(f"{what}: x^T (S_{j} + ... + S_{j + N}) x = {v} is not below alpha |x|^2 = {a * nx}")
                trust.add("exact")
            else:
                if not bool(v < SR.arb_of(a * nx)):
                    raise _Fail(f"{what}: the window at j = {j} is not certified below alpha |x|^2")
                trust |= {"exact", "arb"}
        return trust, notes + [f"{len(pts)} window(s) j(N, alpha) checked"]

    # quick checks -------------------------------------------------------------------------------------
    def _quick(self, W: Any, want: Any, what: str) -> None:
        """Exact (or Arb) check that ``W >= alpha I``; a failure means the kernel's own argument is
        wrong, reported as such."""
        if isinstance(want, tuple):
            _, mu, lower, m = want
            val = SR.arb_of(mu) * lower.arb(m)
            lo = SR.lower_fraction(val)
        else:
            lo = Fraction(want)
        if isinstance(W, flint.arb_mat):
            # certainly not >= (lo - margin) I  implies  not >= alpha I  (alpha >= lo)
            margin = (1 + abs(lo)) / Fraction(2**100)
            bad = L.arb_ge(W, lo - margin) is False
        else:
            bad = not L.loewner_ge(W, lo)
        if bad:
            raise _Fail(f"quick check failed at {what}: the window sum is not >= {float(lo):.6g} I (a kernel bug)")


def divergence_text(lower: SR.MonoSum, var: str) -> str | None:
    """The p-series comparison proving ``sum lower = inf`` (``None`` if the series converges)."""
    w = lower.divergence_witness()
    if w is None:
        return None
    if w.r > 1:
        why = f"geometric growth {_q(w.r)}^{var}"
    else:
        why = f"p-series with p = {_q(w.p)} <= 1"
    return f"sum_{var} lower({var}) >= sum_{var} {w.text(var)} = inf ({why})"


def _check_stated(d: dict[str, Any], key: str, want: str | None, path: str) -> None:
    """A stated closed form (``start``, ``divergence``) must be the one the kernel derives."""
    if key not in d:
        return
    if not isinstance(d[key], str):
        raise ExcitationFormatError(f"{path}.{key}", "expected a text")
    if d[key] != want:
        raise _Fail(f"the stated {key} {d[key]!r} is not the derived {want!r}")


def _dyadic_floor(lower: SR.MonoSum) -> Fraction | None:
    """A rational ``<= sum of lower(m)`` over every dyadic group ``2^j - 1 <= m <= 2^(j+1) - 2``:
    from one monomial ``c (m+a)^(-p)`` with ``0 <= p <= 1`` (``r = 1``): ``c (2 max(a,1))^(-p)``;
    from a nondecreasing one: its value at ``0``.  The largest over the monomials."""
    best: Fraction | None = None
    with flint.ctx.workprec(SR.PREC):
        for t in lower.terms:
            if t.nondecreasing:
                v = SR.lower_fraction(t.at0().arb())
            elif t.r == 1 and 0 <= t.p <= 1:
                A = max(t.a, Fraction(1))
                v = SR.lower_fraction(t.c.arb() * (2 * SR.arb_of(A)) ** (-SR.arb_of(t.p)))
            else:
                continue
            if v > 0 and (best is None or v > best):
                best = v
    return best


def _acc(total: Any, v: Any, c: int) -> Any:
    if isinstance(v, Fraction) and isinstance(total, Fraction):
        return total + c * v
    t = SR.arb_of(total) if isinstance(total, Fraction) else total
    return t + (SR.arb_of(v) if isinstance(v, Fraction) else v) * c


def _gt(v: Any, q: Fraction) -> bool:
    """``v > q`` certainly (an Arb ball above ``q``)."""
    if isinstance(v, Fraction):
        return v > q
    return bool(v > SR.arb_of(q))


def _add(A: Any, B: Any) -> Any:
    if isinstance(A, flint.arb_mat) or isinstance(B, flint.arb_mat):
        return L.to_arb(A) + L.to_arb(B)
    return L.add(A, B)


def _sub(A: Any, B: Any) -> Any:
    if isinstance(A, flint.arb_mat) or isinstance(B, flint.arb_mat):
        return L.to_arb(A) - L.to_arb(B)
    return L.sub(A, B)


def _quad(W: Any, x: tuple[Fraction, ...]) -> Any:
    if isinstance(W, flint.arb_mat):
        xs = [SR.arb_of(v) for v in x]
        n = len(x)
        return sum((xs[i] * W[i, j] * xs[j] for i in range(n) for j in range(n)), flint.arb(0))
    return L.quad(W, x)
