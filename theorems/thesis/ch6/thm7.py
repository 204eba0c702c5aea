"""Chapter 6, section 6.4: Theorem 7 ((6.14)-(6.20)) in full, every display of its proof ((6.21),
(6.22), the chain for A_k, (6.17) by Lemma 8, the chain for (6.18)), the codomain of its J_k, and the
preface's remark that the minimum may be negative.

The cost (6.1) with R_k, alpha_k, S_k of (6.14)-(6.16) is built from its defining sums
(:func:`oracles.numerics.definitions.matrix_forgetting`, exact: every J_k afresh, Pi_i = R_i R_i^+ with the
rank decided exactly, theta_i its own earlier minimisers); the recursion (6.17)-(6.20) is
:func:`oracles.numerics.recursions.theorem7_step`.  Strategies (:func:`theorems.thesis.common.matrix_forgetting.thm7_cases`):
rational nonsingular B_k of every kind (scalar lambda^{-1/2} I with lambda near 0 and 1, scaled
rational orthogonal, signed scaled permutations, triangular and general with condition numbers to
about 1e6), Q_k positive definite (identity and spread), P_0 with spectra over six decades, and a
third of the cases with an exactly singular R_k (the dyadic construction of
:func:`oracles.strategies.singular_R_problems`), where the Pi_k term of (6.18) is needed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import flint

from oracles.numerics.exact import qmat, qvec
from theorems.engine.claims import Measure, Relation, claim, table
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.common.matrix_forgetting import (
    H_THM7,
    cost61,
    eye,
    few,
    fro2,
    is_pd,
    thm7_cases,
    thm7_minima,
    thm7_run,
)

SEC = {"chapter": 6, "section": "6.4", "label": "Theorem 7"}
CASES = thm7_cases()
EXACT = "exact rational arithmetic"

STATEMENT = (
    "Let theta_0 in R^n, P_0 positive definite, phi_k in R^{p x n}, Q_k positive definite, B_k nonsingular, and define "
    "J_k by (6.1) with R_k = P_0^{-1} (k = -1), sum_{i=0}^k B_i^{-T} A_{i-1} B_i^{-1} - sum_{i=1}^k A_{i-1} (k >= 0) "
    "(6.14), alpha_k = theta_0 (k = -1), R_k^+ S_k (k >= 0) (6.15), A_{-1} = P_0^{-1}, S_k = sum_{i=0}^k Pi_{k-1} ... "
    "Pi_i B_i^{-T} A_{i-1} B_i^{-1} theta_i - sum_{i=1}^k Pi_{k-1} ... Pi_i A_{i-1} theta_i (6.16), Pi_i = R_i R_i^+."
)
READING = (
    "Pi_{k-1} ... Pi_i is the empty product I for i = k; theta_i (i >= 1) is the minimiser (6.3) of J_{i-1}; A_{i-1} is "
    "(6.2) for the earlier cost (A_{-1} = P_0^{-1}). The proof's 'from Lemma 1' is read as Proposition 3 (Lemma 1 is "
    "chapter 4's (4.14)-(4.15)); R_k^+ is the Moore-Penrose pseudoinverse."
)


def _min_pivot(A: flint.fmpq_mat) -> flint.fmpq:
    """The smallest pivot of the LDL^T factorisation of a symmetric matrix (> 0 iff positive definite)."""
    n = A.nrows()
    M = [[A[i, j] for j in range(n)] for i in range(n)]
    low = None
    for j in range(n):
        d = M[j][j]
        low = d if low is None or d < low else low
        if d <= 0:
            return d
        for i in range(j + 1, n):
            f = M[i][j] / d
            for c in range(j + 1, n):
                M[i][c] = M[i][c] - f * M[j][c]
    return low


def _both(inputs: Mapping[str, Any]) -> tuple[Any, list[Any]]:
    return thm7_minima(inputs), thm7_run(inputs)


def _rel_a_pd(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = thm7_minima(inputs)
    piv = [_min_pivot(m.A) for m in d.minima]
    k = min(range(len(piv)), key=lambda i: piv[i])
    return Measure(
        margin=piv[k],
        test=">0",
        quantities={"step k of the smallest pivot": k, "ranks of R_k": [m.extras["rank_R"] for m in d.minima]},
    )


def _rel_617(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d, run = _both(inputs)
    tot = sum((fro2(st.P - m.A.inv()) for m, st in zip(d.minima, run)), flint.fmpq(0))
    return Measure(margin=tot, test="==0", quantities={"K": len(run)})


def _rel_618(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d, run = _both(inputs)
    tot = sum((fro2(st.theta - m.theta) for m, st in zip(d.minima, run)), flint.fmpq(0))
    ranks = [m.extras["rank_R"] for m in d.minima]
    return Measure(
        margin=tot,
        test="==0",
        quantities={
            "K": len(run),
            "ranks of R_k": ranks,
            "singular R_k steps": sum(r < len(inputs["theta0"]) for r in ranks),
        },
    )


R_APD = Relation(
    "A_k-positive-definite",
    "A_k of (6.2) with R_k of (6.14) is positive definite for every k (smallest LDL^T pivot > 0)",
    _rel_a_pd,
    trust=EXACT,
)
R_617 = Relation(
    "6.17",
    "P_{k+1} = A_k^{-1} is given by (6.17) with L_k = B_k P_k B_k^T (6.19), for every k",
    _rel_617,
    trust=EXACT,
)
R_618 = Relation(
    "6.18",
    "theta_{k+1} = argmin J_k of (6.1), (6.14)-(6.16) is given by (6.18) with (6.19), (6.20), Pi_k = R_k R_k^+, for every k",
    _rel_618,
    trust=EXACT,
)


claim(
    "ch6.thm7.a-positive-definite", **SEC, equations=("(6.2)", "(6.14)"), kind="theorem", form="inequality",
    statement=STATEMENT + " Then, for all k >= 0, A_k defined by (6.2) is positive definite.", reading=READING,
    uses=("ch6.thm7.proof.a-chain",), hypotheses=H_THM7, checks=[Fuzzed(R_APD, CASES)],
    title="Theorem 7: A_k is positive definite.",
    notes="The smallest LDL^T pivot of A_k built from (6.2), (6.14), exactly, every k up to 5.",
)


claim(
    "ch6.thm7.theorem", **SEC,
    equations=("(6.1)", "(6.3)", "(6.14)", "(6.15)", "(6.16)", "(6.17)", "(6.18)", "(6.19)", "(6.20)"),
    kind="theorem", form="identity",
    statement=STATEMENT + " Furthermore, for all k >= 0, let y_k in R^p, define P_{k+1} = A_k^{-1}, and define "
    "theta_{k+1} by (6.3). Then, for all k >= 0, theta_{k+1} is given by P_{k+1} = L_k - L_k phi_k^T (Q_k^{-1} + phi_k "
    "L_k phi_k^T)^{-1} phi_k L_k (6.17), theta_{k+1} = theta_k + P_{k+1} phi_k^T Q_k (y_k - phi_k theta_k) + P_{k+1} "
    "(Pi_k - I_n) gamma_k (6.18), where L_k = B_k P_k B_k^T (6.19), gamma_k = R_{k-1} alpha_{k-1} + (B_k^{-T} A_{k-1} "
    "B_k^{-1} - A_{k-1}) theta_k (6.20).",
    reading=READING,
    uses=(
        "ch6.thm7.a-positive-definite",
        "ch6.prop3.theorem",
        "ch6.thm7.proof.6-21",
        "ch6.thm7.proof.6-22",
        "ch6.thm7.proof.6-17",
        "ch6.thm7.proof.6-18",
    ),
    hypotheses=H_THM7, checks=[Fuzzed(R_617, CASES, examples=few), Fuzzed(R_618, CASES)],
    title="Theorem 7: matrix-forgetting RLS minimises (6.1) with (6.14)-(6.16).",
    notes="P_{k+1} of (6.17) against A_k^{-1}, and theta_{k+1} of (6.18) against the minimiser of (6.1) built from the sums (6.14)-(6.16), exactly, for every k up to 5; a third of the cases have an exactly singular R_k (the Pi_k term nonzero), the others B_k of every kind.",
)


# ---- the proof ------------------------------------------------------------------------------------------------------
def _prev(d: Any, inputs: Mapping[str, Any], k: int) -> tuple[Any, Any, Any, Any]:
    """``A_{k-1}``, ``R_{k-1}``, ``alpha_{k-1}``, ``theta_k`` from the definition oracle."""
    if k == 0:
        P0i = qmat(inputs["P0"]).inv()
        return P0i, P0i, qvec(inputs["theta0"]), qvec(inputs["theta0"])
    m = d.minima[k - 1]
    return m.A, m.extras["R"], m.extras["alpha"], m.theta


def _Mk(inputs: Mapping[str, Any], A_prev: Any, k: int) -> Any:
    Bi = qmat(inputs["Bs"][k]).inv()
    return Bi.transpose() * A_prev * Bi


def _pinv(R: flint.fmpq_mat) -> flint.fmpq_mat:
    from theorems.thesis.common.matrix_forgetting import EX

    return EX.pinv(R)[0]


def _proof(which: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        d = thm7_minima(inputs)
        n = len(inputs["theta0"])
        links: list[flint.fmpq] = []
        extra: dict[str, Any] = {}
        for k, m in enumerate(d.minima):
            A_prev, R_prev, al_prev, th_k = _prev(d, inputs, k)
            M = _Mk(inputs, A_prev, k)
            R, al, A = m.extras["R"], m.extras["alpha"], m.A
            phi, y = qmat(inputs["phis"][k]), qvec(inputs["ys"][k])
            Qk = qmat(inputs["Qs"][k]) if inputs.get("Qs") else eye(phi.nrows())
            PQP = phi.transpose() * Qk * phi
            if which == "6.21":
                ls = [fro2(R - (R_prev + M - A_prev))]
            elif which == "6.22":
                Rp = _pinv(R)
                ls = [fro2(al - (Rp * R_prev * al_prev + Rp * (M - A_prev) * th_k))]
            elif which == "a-chain":
                t = [A, A_prev + PQP + R - R_prev, A_prev + PQP + M - A_prev, PQP + M]
                ls = [fro2(t[i] - t[i + 1]) for i in range(3)]
                piv = _min_pivot(M)
                extra.setdefault("smallest pivot of B_k^{-T} A_{k-1} B_k^{-1}", piv)
                # "B_k^{-T} A_{k-1} B_k^{-1} is positive definite": a fourth link, zero when it holds
                ls.append(flint.fmpq(0) if piv > 0 else 1 - piv)
            elif which == "6.17":
                P = A_prev.inv()
                L = qmat(inputs["Bs"][k]) * P * qmat(inputs["Bs"][k]).transpose()
                t = [
                    A.inv(),
                    (M + PQP).inv(),
                    L - L * phi.transpose() * (Qk.inv() + phi * L * phi.transpose()).inv() * phi * L,
                ]
                ls = [fro2(t[0] - t[1]), fro2(t[1] - t[2])]
            else:  # the chain for (6.18)
                th1 = m.theta
                P1 = A.inv()
                Rp = _pinv(R)
                Pi = R * Rp
                I = eye(n)
                gamma = R_prev * al_prev + (M - A_prev) * th_k
                t = [
                    th1 - th_k - P1 * phi.transpose() * Qk * (y - phi * th_k),
                    P1 * R * (al - th_k) - P1 * R_prev * (al_prev - th_k),
                    P1 * (R * (Rp * R_prev * al_prev + Rp * (M - A_prev) * th_k - th_k) - R_prev * (al_prev - th_k)),
                    P1 * ((Pi * R_prev * al_prev - R_prev * al_prev) + Pi * (M - A_prev) * th_k - (R - R_prev) * th_k),
                    P1 * ((Pi - I) * R_prev * al_prev + (Pi - I) * (M - A_prev) * th_k),
                    P1 * (Pi - I) * gamma,
                ]
                ls = [fro2(t[i] - t[i + 1]) for i in range(5)]
            links = ls if not links else [a + c for a, c in zip(links, ls)]
        q = {f"link {i + 1} residual (summed over k)": v for i, v in enumerate(links)}
        q.update(extra)
        q["ranks of R_k"] = [mm.extras["rank_R"] for mm in d.minima]
        return Measure(margin=sum(links, flint.fmpq(0)), test="==0", quantities=q)

    return fn


PROOF = {
    "6.21": (
        "ch6.thm7.proof.6-21",
        "R_k = R_{k-1} + B_k^{-T} A_{k-1} B_k^{-1} - A_{k-1} (6.21), R_k of (6.14), R_{-1} = P_0^{-1}",
        ("(6.14)", "(6.21)"),
    ),
    "6.22": (
        "ch6.thm7.proof.6-22",
        "alpha_k = R_k^+ R_{k-1} alpha_{k-1} + R_k^+ (B_k^{-T} A_{k-1} B_k^{-1} - A_{k-1}) theta_k (6.22), alpha_k of (6.15)-(6.16)",
        ("(6.15)", "(6.16)", "(6.22)"),
    ),
    "a-chain": (
        "ch6.thm7.proof.a-chain",
        "A_k = A_{k-1} + phi_k^T Q_k phi_k + R_k - R_{k-1} = A_{k-1} + phi_k^T Q_k phi_k + B_k^{-T} A_{k-1} B_k^{-1} - "
        "A_{k-1} = phi_k^T Q_k phi_k + B_k^{-T} A_{k-1} B_k^{-1}; B_k^{-T} A_{k-1} B_k^{-1} is positive definite",
        ("(6.8)", "(6.21)"),
    ),
    "6.17": (
        "ch6.thm7.proof.6-17",
        "P_{k+1} = (B_k^{-T} A_{k-1} B_k^{-1} + phi_k^T Q_k phi_k)^{-1} = L_k - L_k phi_k^T (Q_k^{-1} + phi_k L_k "
        "phi_k^T)^{-1} phi_k L_k (Lemma 8 with A = B_k^{-T} A_{k-1} B_k^{-1}, U = phi_k^T, C = Q_k, V = phi_k)",
        ("(6.17)", "(6.19)", "(6.38)"),
    ),
    "6.18": (
        "ch6.thm7.proof.6-18",
        "theta_{k+1} - theta_k - P_{k+1} phi_k^T Q_k (y_k - phi_k theta_k) = P_{k+1} R_k (alpha_k - theta_k) - P_{k+1} "
        "R_{k-1}(alpha_{k-1} - theta_k) = P_{k+1}[R_k(R_k^+ R_{k-1} alpha_{k-1} + R_k^+ [...] theta_k - theta_k) - "
        "R_{k-1}(alpha_{k-1} - theta_k)] = P_{k+1}[(Pi_k R_{k-1} alpha_{k-1} - R_{k-1} alpha_{k-1}) + Pi_k (...) theta_k - "
        "(R_k - R_{k-1}) theta_k] = P_{k+1}[(Pi_k - I_n) R_{k-1} alpha_{k-1} + (Pi_k - I_n)(...) theta_k] = P_{k+1} (Pi_k "
        "- I_n) gamma_k",
        ("(6.18)", "(6.20)", "(6.21)", "(6.22)"),
    ),
}
R_PROOF = {k: Relation(f"proof.{k}", t, _proof(k), trust=EXACT) for k, (_, t, _) in PROOF.items()}
USES = {
    "6.21": (),
    "6.22": (),
    "a-chain": ("ch6.prop3.theorem", "ch6.thm7.proof.6-21"),
    "6.17": ("ch6.appendix.lemma8", "ch6.thm7.proof.a-chain"),
    "6.18": ("ch6.prop3.theorem", "ch6.thm7.proof.6-21", "ch6.thm7.proof.6-22"),
}

# the displays of the proof of Theorem 7: claims that differ only in their link, one table
table(
    ("id", "equations", "statement", "uses", "checks"),
    [
        (cid, eqs, f"Proof of Theorem 7: {text}.", USES[k], [Fuzzed(R_PROOF[k], CASES, examples=few)])
        for k, (cid, text, eqs) in PROOF.items()
    ],
    **SEC, kind="proof step", form="identity", reading=READING, hypotheses=H_THM7,
    title="A display of the proof of Theorem 7, link by link.",
    notes="Each link exactly, every k up to 5, with R_k, alpha_k, theta_i, A_i from the sums (6.14)-(6.16); a third "
    "of the cases with an exactly singular R_k.",
)


# ---- the codomain of J_k and the negative minimum ---------------------------------------------------------------
def _rel_min_nonneg(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = thm7_minima(inputs)
    vals = [m.value for m in d.minima]
    k = min(range(len(vals)), key=lambda i: vals[i])
    return Measure(
        margin=vals[k], test=">=0", quantities={"step k": k, "min J_k": vals[k], "R_k": d.minima[k].extras["R"]}
    )


def _rel_negative(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d, run = _both(inputs)
    vals = [m.value for m in d.minima]
    k = min(range(len(vals)), key=lambda i: vals[i])
    same = all(fro2(st.theta - m.theta) == 0 for m, st in zip(d.minima, run))
    Jrec = cost61(
        inputs["phis"][: k + 1],
        inputs["ys"][: k + 1],
        inputs["Qs"][: k + 1],
        d.minima[k].extras["R"],
        d.minima[k].extras["alpha"],
        run[k].theta,
    )
    q = {"step k": k, "min J_k": vals[k], "J_k at the recursion's theta_{k+1}": Jrec, "recursion = minimiser": same}
    if not same or not is_pd(d.minima[k].A):
        return Measure(margin=flint.fmpq(-1), test=">0", quantities=q)
    return Measure(margin=-vals[k], test=">0", quantities=q)


R_CODOMAIN = Relation(
    "J_k-nonnegative",
    "J_k of (6.1) with (6.14)-(6.16) takes values in [0, oo): every minimum (6.5) J_k(theta_{k+1}) >= 0",
    _rel_min_nonneg,
    trust=EXACT,
)
R_NEGATIVE = Relation(
    "negative-minimum",
    "the minimum of J_k is negative while A_k is positive definite and the matrix-forgetting recursion (6.17)-(6.18) "
    "is its minimiser",
    _rel_negative,
    trust=EXACT,
)
CRF_QUARTER = {  # RLS-CRF (B_k = lambda^{-1/2} I, lambda = 1/4) on noise-free data y_k = phi_k theta, theta = 1
    "P0": [[1]],
    "theta0": [0],
    "phis": [[[1]], [[1]]],
    "ys": [[1], [1]],
    "Bs": [[[2]], [[2]]],
    "Qs": [[[1]], [[1]]],
}
CRF_NOTE = "RLS-CRF with lambda = 1/4 (B_k = 2), n = p = 1, P_0 = 1, theta_0 = 0, phi_0 = phi_1 = 1, y = phi theta with theta = 1"


def check_codomain(ctx: Any) -> Any:
    """The minima (6.5) of the costs (6.1), (6.14)-(6.16), exactly: fuzzed, on RLS-CRF with noise-free data, and on the first 9 samples of section 6.6's example (scenario sec6.6, seed 0) with the B_k its RLS-VDF run used (exact binary values of the floats)."""
    from theorems.engine.sources import given

    yield given(
        ctx, R_CODOMAIN, example_inputs(9), what="section 6.6's data (seed 0), k = 0..8, the B_k of its RLS-VDF run"
    )


claim(
    "ch6.thm7.codomain", **SEC, equations=("(6.1)", "(6.5)", "(6.14)"), kind="theorem", form="inequality",
    statement="... define J_k: R^n -> [0, oo) by (6.1) with R_k (6.14) and alpha_k (6.15).",
    reading="The declared codomain: J_k(theta) >= 0 for all theta, i.e. every minimum (6.5) is >= 0.",
    hypotheses=H_THM7,
    checks=[Fuzzed(R_CODOMAIN, CASES, examples=few, shrink_steps=5), Given(R_CODOMAIN, CRF_QUARTER, CRF_NOTE), Computed(check_codomain, trust="exact rational arithmetic")],
    title="Theorem 7's J_k: R^n -> [0, oo) on its own data, and on the data of section 6.6.",
    notes="Forgetting (B_k^{-T} A_{k-1} B_k^{-1} < A_{k-1}) makes R_k = R_{k-1} + B_k^{-T} A_{k-1} B_k^{-1} - A_{k-1} decrease; on the CRF instance R_1 = -11/16 and min J_1 = -2/231 (ordinary, noise-free data); on the example's data min J_8 = -37.4. The preface concedes negative minima (ch6.thm7.negative-minimum); the declared codomain is what fails.",
)


def example_inputs(K: int) -> dict[str, Any]:
    """The first ``K`` samples of scenario sec6.6 (seed 0) with the forgetting matrices of its RLS-VDF run, as exact
    inputs (the binary values of the floats)."""
    from fractions import Fraction

    import estimators as E
    from estimators.scenarios import scenario

    sc = scenario("sec6.6")
    d = sc.generate(seed=0, horizon=K)
    tr = E.run(sc.estimators()["vdf"](sc.theta0.copy(), sc.P0.copy()), d.phis, d.ys)

    def fr(a: Any) -> Any:
        return [fr(x) for x in a] if hasattr(a, "__len__") else Fraction(float(a))

    return {
        "P0": fr(sc.P0),
        "theta0": fr(sc.theta0),
        "phis": fr(d.phis),
        "ys": fr(d.ys),
        "Bs": fr(tr.extras["B"]),
        "Qs": [[[Fraction(1)]] for _ in range(K)],
    }


claim(
    "ch6.thm7.negative-minimum", chapter=6, section="6.1", label="Preface (Theorem 7)",
    equations=("(6.1)", "(6.5)"), kind="remark", form="existence",
    statement="Perhaps the most philosophically disturbing feature of this cost is the fact that it allows the minimum "
    "to become negative! ... What can be said is that the negative minimum is the true global minimum, since the cost is "
    "strictly convex, and the minimizer is truly the matrix-valued RLS estimate.",
    reading="There are data (here RLS-CRF on noise-free data) where min J_k < 0 while A_k is positive definite and the "
    "recursion (6.17)-(6.18) gives the minimiser.",
    hypotheses=H_THM7, checks=[Given(R_NEGATIVE, CRF_QUARTER, CRF_NOTE, instance=False)],
    title="Section 6.1: the minimum of the matrix-forgetting cost may be negative.",
    notes="One instance, exactly: min J_1 = -2/231, A_1 = 21/16 > 0, and the recursion's theta_2 is the minimiser.",
)


_ = qvec
