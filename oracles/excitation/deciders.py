"""Deciders with certificates: the search that classifies a family for every condition of chapter 7.

:func:`decide` returns, for each class of :data:`oracles.excitation.definitions.CLASSES` that
applies, either a :class:`~oracles.excitation.kernel.Certificate` accepted by the kernel or the
reason it stays undecided.  The search is complete for families whose terms have monomial bounds
(:mod:`oracles.excitation.series`) and periodic patterns (fixed, cycle, rotation), and whose
pulses are at polynomial positions; direction patterns enter the refutations through their
quadratic forms.

How each class is searched (``D`` a set of terms, ``A_t`` their period sums, ``x`` a rational
vector of the null space of ``sum_{t in D} A_t``):

=========  ========================================================================================
GPE-1      refuted by ``x`` annihilated by every term but the initial ones; else proved by the
           spanning terms (positive weights, ``sum A_t > 0``) or from WPE
(7.15)     refuted by ``x`` in the null space of the terms not proved summable: then
           ``sum_k x^T S_k x`` is summed (exactly or by Arb) -- also refutes WPE, MEOP, OP
WPE        proved by a uniform BIP over the non-summable smooth terms (``sum A_t > 0``) or a BIP
           aligned with one pulse term, with the lower bound ``mu c (m + a)^(-p)``, ``p <= 1``
MEOP, OP   the WPE BIP itself when its lower bound has a positive infimum, else its dyadic
           grouping (Theorem 12's construction in closed form)
GPE-2      from WPE; else refuted by ``x`` with ``sum_k (k+1) x^T S_k x < inf``; else proved by
           growing windows ``N_k = T (k+1) - 1`` over the terms with ``sum (k+1) w = inf``
PE         refuted by ``x`` along which every term vanishes (windows ``j(N, alpha)`` found);
           else proved by the periodic minorant of the terms with weights bounded below
=========  ========================================================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint

from oracles.excitation import analysis as AN
from oracles.excitation import definitions as D
from oracles.excitation import grammar as G
from oracles.excitation import linalg as L
from oracles.excitation import series as SR
from oracles.excitation.kernel import (
    SAMPLE_HORIZON,
    Certificate,
    Kernel,
    _bip,
    _dyadic_floor,
    bip_start_text,
    divergence_text,
)
from oracles.excitation.sequences import Family

__all__ = ["Decision", "decide", "round_up", "pe_window"]

#: grid of (N, alpha) at which a PE refutation's windows are searched
PE_GRID = ((0, Fraction(1, 2)), (2, Fraction(1, 4)), (8, Fraction(1, 10)))
PE_SEARCH = 4_000


@dataclass
class Decision:
    """The classification of one family: a certificate per decided class, a reason per undecided."""

    family: Family
    certificates: dict[str, Certificate] = field(default_factory=dict)
    undecided: dict[str, str] = field(default_factory=dict)

    @property
    def has(self) -> list[str]:
        return [c for c in D.CLASSES if c in self.certificates and self.certificates[c].holds]

    @property
    def lacks(self) -> list[str]:
        return [c for c in D.CLASSES if c in self.certificates and not self.certificates[c].holds]

    def summary(self) -> str:
        parts = [f"has {', '.join(self.has) or '-'}", f"lacks {', '.join(self.lacks) or '-'}"]
        if self.undecided:
            parts.append(f"undecided {', '.join(self.undecided)}")
        return "; ".join(parts)


def round_up(q: Fraction, digits: int = 8) -> Fraction:
    """A short rational ``>= q``."""
    if q.denominator == 1:
        return q
    s = 10**digits
    return Fraction(math.ceil(q * s), s)


def round_down(q: Fraction, digits: int = 8) -> Fraction:
    if q.denominator == 1:
        return q
    s = 10**digits
    return Fraction(math.floor(q * s), s)


def _vec_text(x: tuple[Fraction, ...]) -> list[str]:
    return [str(v.numerator) if v.denominator == 1 else f"{v.numerator}/{v.denominator}" for v in x]


def _q(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


class _Search:
    def __init__(self, f: Family):
        self.f = f
        self.info = AN.term_info(f)
        self.kernel = Kernel(f)
        self.out = Decision(f)

    # bookkeeping ----------------------------------------------------------------------------------
    def accept(self, cert: Certificate) -> bool:
        v = self.kernel.verify(cert)
        if not v.ok:
            self.out.undecided.setdefault(cert.cls, f"candidate {cert.method} certificate rejected: {v.reason}")
            return False
        cert = Certificate(cert.cls, cert.holds, cert.method, cert.data, tuple(sorted(v.trust)), cert.note)
        self.out.certificates[cert.cls] = cert
        self.out.undecided.pop(cert.cls, None)
        self.kernel.certs[(cert.cls, cert.holds)] = cert
        return True

    def has(self, cls: str) -> bool:
        c = self.out.certificates.get(cls)
        return c is not None and c.holds

    def lacks(self, cls: str) -> bool:
        c = self.out.certificates.get(cls)
        return c is not None and not c.holds

    # helpers ----------------------------------------------------------------------------------------
    def candidates(self, excluded: list[AN.TermInfo]) -> list[tuple[Fraction, ...]]:
        """Rational directions ``x`` annihilated by every term of ``excluded`` (direction patterns
        cannot be excluded this way: their presence leaves no candidate)."""
        n = self.f.n
        S = L.zeros(n)
        for info in excluded:
            M = AN.span_matrix(info, n)
            if M is None:
                return []
            S = L.add(S, M)
        basis = L.nullspace(S)
        # prefer coordinate vectors in the null space (readable), then the basis
        out = []
        for i in range(n):
            e = tuple(Fraction(int(j == i)) for j in range(n))
            if L.quad(S, e) == 0:
                out.append(e)
        out += [b for b in basis if b not in out]
        return out

    def periodic(self, info: AN.TermInfo) -> bool:
        t = info.term
        return t.kind != "initial" and t.pattern is not None and t.pattern.kind in ("fixed", "cycle")

    def mu_of(self, A: L.QMat) -> Fraction | None:
        lo, _ = L.lambda_min_bounds(A)
        if lo <= 0:
            return None
        mu = round_down(lo, 12)
        if mu <= 0 or not L.loewner_ge(A, mu):
            mu = lo
        return mu

    def common_lower(self, bounds: list[SR.MonoSum], *, weighted: bool = False) -> SR.MonoSum | None:
        """``c (m + A)^(-p)`` below every bound, diverging (``p <= 1``), from their witnesses."""
        cs, ps, As = [], [], []
        for b in bounds:
            w = b.divergence_witness()
            if w is None:
                return None
            if w.p < 0 or w.nondecreasing:
                cs.append(SR.lower_fraction(w.at0().arb()))
                ps.append(Fraction(0))
                As.append(Fraction(1))
            else:
                cs.append(w.c.lower())
                ps.append(w.p)
                As.append(w.a)
        c = round_down(min(cs), 12)
        if c <= 0:
            return None
        p = max(ps)
        A = max([Fraction(1)] + As)
        return SR.MonoSum((SR.Mono.make(c, A, p, 1),))

    # GPE-1 ------------------------------------------------------------------------------------------
    def gpe1(self) -> None:
        rest = [i for i in self.info if i.kind != "initial"]
        K = max([len(i.term.values) for i in self.info if i.kind == "initial"] + [0])
        others = [i for i in rest if not (i.term.pattern is not None and i.term.pattern.kind == "direction")]
        for x in self.candidates(others)[:8]:
            data = {"x": _vec_text(x), "from": K}
            if self.accept(Certificate("GPE-1", False, "annihilated-direction", data)):
                return
        # proof: spanning periodic terms with positive weights
        span = [i for i in rest if self.periodic(i) and i.positive]
        if span:
            A = L.zeros(self.f.n)
            for i in span:
                assert i.block is not None
                A = L.add(A, i.block)
            mu = self.mu_of(A)
            if mu is not None:
                self.accept(Certificate("GPE-1", True, "spanning", {"terms": [i.index for i in span], "mu": _q(mu)}))
                return
        rot = [i for i in rest if i.term.pattern is not None and i.term.pattern.kind == "rotation" and i.positive]
        for i in rot:
            assert i.term.pattern is not None
            mu = self.mu_of(i.term.pattern.rotation_block(self.f.n))
            if mu is not None and self.accept(
                Certificate("GPE-1", True, "spanning", {"terms": [i.index], "mu": _q(mu)})
            ):
                return
        self.out.undecided.setdefault("GPE-1", "no annihilated direction and no spanning periodic terms")

    # (7.15), WPE, MEOP, OP ------------------------------------------------------------------------------
    def summable(self) -> None:
        rest = [i for i in self.info if i.kind != "initial"]
        not_summable = [i for i in rest if i.upper is None or not i.upper.summable]
        # direction-pattern terms are checked through their quadratic forms, not excluded
        excl = [i for i in not_summable if not (i.term.pattern is not None and i.term.pattern.kind == "direction")]
        for x in self.candidates(excl)[:8]:
            B, _ = AN.direction_sum(self.f, x, weighted=False)
            if B is None:
                continue
            data = {"x": _vec_text(x), "bound": _q(round_up(B))}
            if self.accept(Certificate("7.15", False, "summable-direction", data)):
                return

    def wpe(self) -> None:
        if self.lacks("7.15"):
            return
        rest = [i for i in self.info if i.kind != "initial"]
        smooth = [
            i
            for i in rest
            if i.kind == "smooth"
            and self.periodic(i)
            and i.lower is not None
            and i.lower.divergence_witness() is not None
        ]
        tried = []
        if smooth:
            tried.append(("uniform", smooth))
        for i in rest:
            if (
                i.kind == "pulse"
                and self.periodic(i)
                and i.lower is not None
                and i.lower.divergence_witness() is not None
            ):
                tried.append(("pulse", [i]))
            if (
                i.kind == "smooth"
                and i.term.pattern is not None
                and i.term.pattern.kind == "rotation"
                and i.lower is not None
                and i.lower.divergence_witness() is not None
            ):
                tried.append(("rotation", [i]))
        for kind, infos in tried:
            cert = self._wpe_cert(kind, infos)
            if cert is not None and self.accept(cert):
                return
        self.out.undecided.setdefault("WPE", "no BIP found: the non-summable terms do not span R^n by themselves")

    def _wpe_cert(self, kind: str, infos: list[AN.TermInfo]) -> Certificate | None:
        n = self.f.n
        if kind == "uniform":
            assert all(i.period is not None for i in infos)
            Lw = max(i.period for i in infos if i.period is not None)
            A = L.zeros(n)
            bounds = []
            for i in infos:
                assert i.block is not None and i.period is not None and i.lower is not None
                A = L.add(A, i.block)
                r = i.term.repeat
                bounds.append(i.lower.subst(-(-Lw // r), -(-(Lw - 1) // r)).scale(Lw // i.period))
            bip = {"kind": "uniform", "length": Lw}
        elif kind == "rotation":
            i = infos[0]
            assert i.term.pattern is not None and i.lower is not None
            Lw = n
            A = i.term.pattern.rotation_block(Lw)
            r = i.term.repeat
            bounds = [i.lower.subst(-(-Lw // r), -(-(Lw - 1) // r))]
            bip = {"kind": "uniform", "length": Lw}
        else:
            i = infos[0]
            assert i.block is not None and i.period is not None and i.lower is not None
            q = i.period
            A = i.block
            bounds = [i.lower.subst(q, q - 1)]
            bip = {"kind": "pulse-aligned", "term": i.index, "every": q}
        mu = self.mu_of(A)
        if mu is None:
            return None
        g = self.common_lower(bounds)
        if g is None:
            return None
        bip["start"] = bip_start_text(_bip(bip, "bip", self.f), self.f)
        data = {"bip": bip, "terms": [i.index for i in infos], "mu": _q(mu), "lower": g.to_json()}
        data["divergence"] = divergence_text(g, "m")
        return Certificate("WPE", True, "bip", data)

    def meop(self) -> None:
        for cls in ("MEOP", "OP"):
            if not D.applicable(cls, self.f.n):
                continue
            if self.lacks("7.15"):
                self.accept(Certificate(cls, False, "via", {"via": "7.15"}))
                continue
            w = self.out.certificates.get("WPE")
            if w is None or not w.holds or w.method != "bip":
                self.out.undecided.setdefault(cls, "WPE is not established by a BIP")
                continue
            lower = SR.MonoSum.from_json(w.data["lower"])
            mu = Fraction(w.data["mu"])
            c = lower.inf_lower()
            if c is not None and c > 0:
                data = dict(w.data, inf=_q(round_down(mu * c, 12)))
            else:
                fl = _dyadic_floor(lower)
                if fl is None:
                    self.out.undecided.setdefault(cls, "the WPE lower bound has no p-series witness for grouping")
                    continue
                base = {k: v for k, v in w.data["bip"].items() if k != "start"}
                bip = {"kind": "dyadic", "of": base}
                bip["start"] = bip_start_text(_bip(bip, "bip", self.f), self.f)
                data = dict(w.data, bip=bip, inf=_q(round_down(mu * fl, 12)))
                data.pop("divergence", None)
            self.accept(
                Certificate(cls, True, "bip", data, note="Theorem 12 / Corollary 4: windows grouped dyadically")
            )

    def c715(self) -> None:
        if self.lacks("7.15"):
            return
        w = self.out.certificates.get("WPE")
        if w is not None and w.holds:
            self.accept(Certificate("7.15", True, "from-wpe", {"wpe": w.to_json()}))
        else:
            self.out.undecided.setdefault("7.15", "neither a summable direction nor a BIP was found")

    # GPE-2 --------------------------------------------------------------------------------------------
    def gpe2(self) -> None:
        if self.lacks("GPE-1"):
            self.accept(Certificate("GPE-2", False, "via", {"via": "GPE-1"}))
            return
        w = self.out.certificates.get("WPE")
        if w is not None and w.holds:
            self.accept(Certificate("GPE-2", True, "from-wpe", {"wpe": w.to_json()}))
            return
        rest = [i for i in self.info if i.kind != "initial"]
        heavy = [i for i in rest if i.upper is None or not i.upper.weighted_summable]
        excl = [i for i in heavy if not (i.term.pattern is not None and i.term.pattern.kind == "direction")]
        for x in self.candidates(excl)[:8]:
            B, _ = AN.direction_sum(self.f, x, weighted=True)
            if B is None:
                continue
            if self.accept(
                Certificate(
                    "GPE-2", False, "weighted-summable-direction", {"x": _vec_text(x), "bound": _q(round_up(B))}
                )
            ):
                return
        # proof by growing windows
        terms = [
            i
            for i in rest
            if i.kind == "smooth"
            and self.periodic(i)
            and i.lower is not None
            and not i.lower.is_zero
            and i.lower.weighted_divergence_witness() is not None
        ]
        if terms:
            T = max(i.period for i in terms if i.period is not None)
            A = L.zeros(self.f.n)
            bounds = []
            for i in terms:
                assert i.block is not None and i.period is not None and i.lower is not None
                A = L.add(A, i.block)
                r = i.term.repeat
                G_t = i.lower.subst(-(-(T + 1) // r), -(-(T - 1) // r)).times_linear(1, upper=False)
                bounds.append(G_t.scale(T // i.period))
            mu = self.mu_of(A)
            g = self.common_lower(bounds)
            if mu is not None and g is not None:
                data = {"terms": [i.index for i in terms], "T": T, "mu": _q(mu), "lower": g.to_json()}
                data["N_k"] = f"{T}*(k + 1) - 1" if T > 1 else "k"
                data["divergence"] = divergence_text(g, "k")
                if self.accept(Certificate("GPE-2", True, "growing-windows", data)):
                    return
        self.out.undecided.setdefault("GPE-2", "no weighted-summable direction and no growing windows found")

    # PE -------------------------------------------------------------------------------------------------
    def pe(self) -> None:
        rest = [i for i in self.info if i.kind != "initial"]

        def vanishing_type(i: AN.TermInfo) -> bool:
            if i.kind == "pulse" and (i.degree or 0) >= 2:
                return True
            return i.upper is not None and i.upper.decays

        heavy = [i for i in rest if not vanishing_type(i)]
        excl = [i for i in heavy if not (i.term.pattern is not None and i.term.pattern.kind == "direction")]
        for x in self.candidates(excl)[:8]:
            ok, _ = AN.vanishing(self.f, x)
            if not ok:
                continue
            data: dict[str, Any] = {"x": _vec_text(x)}
            win = pe_window(self.f, x)
            samples = []
            if win is not None:
                data["window"] = win
                je = G.parse(win, variables=("N", "alpha"))
                for N, a in PE_GRID:
                    jv = G.evaluate_number(je, {"N": N, "alpha": a})
                    if jv + N <= SAMPLE_HORIZON:
                        samples.append([N, _q(a), int(jv)])
            else:
                for N, a in PE_GRID:
                    j = self._search_window(x, N, a)
                    if j is not None:
                        samples.append([N, _q(a), j])
            data["samples"] = samples
            if self.accept(Certificate("PE", False, "vanishing-direction", data)):
                return
        if self.lacks("7.15"):
            self.accept(Certificate("PE", False, "via", {"via": "7.15"}))
            return
        if self.lacks("GPE-2") or self.lacks("GPE-1"):
            self.accept(Certificate("PE", False, "via", {"via": "GPE-2" if self.lacks("GPE-2") else "GPE-1"}))
            return
        cert = self._pe_proof(heavy)
        if cert is not None and self.accept(cert):
            return
        self.out.undecided.setdefault("PE", "no vanishing direction and no periodic minorant found")

    def _search_window(self, x: tuple[Fraction, ...], N: int, alpha: Fraction) -> int | None:
        """The first ``j`` with ``x^T (S_j + ... + S_{j+N}) x < alpha |x|^2``, searched exactly on
        prefixes of growing length (up to :data:`PE_SEARCH`)."""
        nx = sum((v * v for v in x), Fraction(0))
        K, done = 256, 0
        while True:
            q = [_quadv(M, x) for M in self.f.prefix(min(K, PE_SEARCH)).mats]
            for j in range(done, len(q) - N):
                if _lt(_sumv(q[j : j + N + 1]), alpha * nx):
                    return j
            done = max(0, len(q) - N)
            if K >= PE_SEARCH:
                return None
            K *= 4

    def _pe_proof(self, heavy: list[AN.TermInfo]) -> Certificate | None:
        terms = [i for i in heavy if i.lower is not None and (i.lower.inf_lower() or 0) > 0]
        rot = [i for i in terms if i.term.pattern is not None and i.term.pattern.kind == "rotation"]
        per = [i for i in terms if self.periodic(i) and (i.kind == "smooth" or i.degree == 1)]
        n = self.f.n
        options: list[list[AN.TermInfo]] = []
        if per:
            options.append(per)
        options += [[i] for i in rot]
        for opt in options:
            if opt[0].term.pattern is not None and opt[0].term.pattern.kind == "rotation":
                N = n - 1
                assert opt[0].term.pattern is not None
                A = opt[0].term.pattern.rotation_block(N + 1)
            else:
                N = 0
                A = L.zeros(n)
                for i in opt:
                    assert i.period is not None and i.block is not None
                    A = L.add(A, i.block)
                    if i.kind == "smooth":
                        N = max(N, i.period - 1)
                    else:
                        s, g = int(i.term.positions[0]), int(i.term.positions[1])
                        N = max(N, s + g * (i.period - 1), g * i.period - 1)
            mu = self.mu_of(A)
            if mu is None:
                continue
            caps = []
            for i in opt:
                assert i.lower is not None
                c = i.lower.inf_lower()
                assert c is not None
                if i.term.pattern is not None and i.term.pattern.kind == "rotation":
                    B = 1
                elif i.kind == "smooth":
                    assert i.period is not None
                    B = (N + 1) // i.period
                else:
                    assert i.period is not None
                    s, g = int(i.term.positions[0]), int(i.term.positions[1])
                    cnt = min((N + 1) // g, ((N - s) // g + 1) if N >= s else 0)
                    B = cnt // i.period
                caps.append(B * c)
            alpha = round_down(mu * min(caps), 12)
            if alpha <= 0:
                continue
            data = {"N": N, "alpha": _q(alpha), "terms": [i.index for i in opt], "mu": _q(mu)}
            return Certificate("PE", True, "periodic-minorant", data)
        return None

    # the implied entries -------------------------------------------------------------------------------
    def propagate(self) -> None:
        """Fill classes implied by established ones (``via`` certificates); a refutation is taken
        from the weakest refuted class, a proof from the strongest proved one."""
        order = ("GPE-1", "GPE-2", "7.15", "WPE", "MEOP", "OP", "PE")
        for cls in D.classes_for(self.f.n):
            if cls in self.out.certificates:
                continue
            for other in [c for c in order + tuple(reversed(order)) if D.applicable(c, self.f.n)]:
                c = self.out.certificates.get(other)
                if c is None or other == cls:
                    continue
                if c.holds and D.implies(other, cls):
                    if self.accept(Certificate(cls, True, "via", {"via": other})):
                        break
                if not c.holds and D.implies(cls, other):
                    if self.accept(Certificate(cls, False, "via", {"via": other})):
                        break


def _quadv(M: Any, x: tuple[Fraction, ...]) -> Any:
    if isinstance(M, flint.arb_mat):
        n = len(x)
        xs = [SR.arb_of(v) for v in x]
        return sum((xs[i] * M[i, j] * xs[j] for i in range(n) for j in range(n)), flint.arb(0))
    return L.quad(M, x)


def _sumv(vals: list[Any]) -> Any:
    if all(isinstance(v, Fraction) for v in vals):
        return sum(vals, Fraction(0))
    tot = flint.arb(0)
    for v in vals:
        tot += SR.arb_of(v) if isinstance(v, Fraction) else v
    return tot


def _lt(w: Any, q: Fraction) -> bool:
    if isinstance(w, Fraction):
        return w < q
    return bool(w < SR.arb_of(q))


def pe_window(f: Family, x: tuple[Fraction, ...]) -> str | None:
    """A closed form ``j(N, alpha)`` of a window ``j..j+N`` where PE fails along ``x``.

    Smooth terms only: the share of term ``t`` in ``x^T S_i x`` is at most ``u_t(floor(i/r_t))``,
    a sum of nonincreasing monomials; with ``M`` monomials in all, the window's sum is below
    ``alpha |x|^2`` once each monomial is below ``eps = alpha |x|^2 / (M (N+1))`` at
    ``floor(j/r_t)``: for ``c (i+a)^(-p) rho^i`` with ``p > 0`` that is
    ``i >= ceil((c M (N+1) / (alpha |x|^2))^(1/p))``, with ``p = 0 < 1 - rho`` (Bernoulli's
    ``rho^-i >= 1 + i (1/rho - 1)``) ``i >= ceil(c M (N+1) / (alpha |x|^2 (1/rho - 1)))``; ``j`` is the
    largest of them (rational closed forms: no tie of a ``log`` at an integer to decide).
    One pulse term at quadratic positions and nothing else: ``j = p(m*) + 1`` with ``m*`` the first
    gap of ``N + 1`` zeros.  Otherwise ``None`` (the decider searches windows instead).
    """
    qbs = AN.quad_bounds(f, x)
    live = [(info, qb) for info, qb in zip(AN.term_info(f), qbs) if not qb.zero]
    nx = sum((v * v for v in x), Fraction(0))
    if live and all(info.kind == "smooth" for info, _ in live):
        monos = []
        for info, qb in live:
            if qb.upper is None or not qb.upper.nonincreasing or not qb.upper.decays:
                return None
            monos += [(info.term.repeat, m) for m in qb.upper.terms]
        M = len(monos)
        parts = []
        for r, mono in monos:
            c = mono.c.upper()
            scale = f"{_q(c * M)}*(N + 1)/({_q(nx)}*alpha)"
            if mono.p > 0:
                if mono.p.denominator > 8:
                    return None
                i = f"ceil(({scale})^({_q(1 / mono.p)}))"
            elif mono.r < 1:
                # Bernoulli: rho^-i >= 1 + i (1/rho - 1), so rho^i < eps/c once i >= c/(eps (1/rho - 1))
                i = f"ceil(({scale})/{_q(1 / mono.r - 1)})"
            else:
                return None
            parts.append(i if r == 1 else f"{r}*({i})")
        return parts[0] if len(parts) == 1 else "max(" + ", ".join(parts) + ")"
    if len(live) == 1 and live[0][0].kind == "pulse" and live[0][0].degree == 2:
        p = live[0][0].term.positions
        # gap after pulse m: p(m+1) - p(m) - 1 = 2 c2 m + c2 + c1 - 1
        a1, a0 = 2 * p[2], p[2] + p[1] - 1
        ms = f"max(0, ceil((N + 1 - {_q(a0)})/{_q(a1)}))"
        return f"{_q(p[2])}*({ms})^2 + {_q(p[1])}*({ms}) + {_q(p[0])} + 1"
    return None


def decide(family: Family) -> Decision:
    """Classify ``family`` for every class of chapter 7 that applies (see the module docstring)."""
    s = _Search(family)
    steps = (
        (s.gpe1, "GPE-1"),
        (s.summable, "7.15"),
        (s.wpe, "WPE"),
        (s.meop, "MEOP"),
        (s.c715, "7.15"),
        (s.gpe2, "GPE-2"),
        (s.pe, "PE"),
    )
    for step, cls in steps:
        try:
            step()
        except (ArithmeticError, ValueError) as exc:  # the sequence could not be evaluated far out
            s.out.undecided.setdefault(cls, f"evaluating the sequence failed: {type(exc).__name__}: {exc}")
    if s.lacks("GPE-1"):
        for cls in D.classes_for(family.n):
            if cls not in s.out.certificates:
                s.accept(Certificate(cls, False, "via", {"via": "GPE-1"}))
    if not s.has("GPE-1") and not s.lacks("GPE-1"):
        for via in ("PE", "WPE", "GPE-2"):
            if s.has(via):
                s.accept(Certificate("GPE-1", True, "via", {"via": via}))
                break
    s.propagate()
    for cls in D.classes_for(family.n):
        if cls not in s.out.certificates:
            s.out.undecided.setdefault(cls, "no certificate found")
    s.out.undecided = {c: r for c, r in s.out.undecided.items() if c not in s.out.certificates}
    unbounded = [i for i in s.info if i.kind != "initial" and i.lower is None]
    if unbounded and s.out.undecided:
        why = "; ".join(
            f"term {i.index}: the weight {G.unparse(i.term.weight)} has no proved monomial bounds (neither a sum of "
            "c (k+a)^(-p) r^k nor a rational function positive on [0, inf))"
            for i in unbounded
            if i.term.weight is not None
        )
        s.out.undecided = {c: f"{r} [{why}]" for c, r in s.out.undecided.items()}
    return s.out
