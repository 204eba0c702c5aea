"""Chapter 6, section 6.3: Proposition 3 ((6.8)-(6.9)) and every display of its proof.

``theta_k`` (k >= 1) is the minimiser of ``J_{k-1}`` (Proposition 2), ``theta_0`` given.  The
strategies (:func:`theorems.thesis.common.matrix_forgetting.prop3_cases`) draw each ``R_k`` symmetric of every
kind -- singular and indefinite included -- and ``R_{-1}`` singular with ``alpha_{-1} - theta_0`` in
its kernel (the case the hypothesis ``R_{-1}(alpha_{-1} - theta_0) = 0`` allows besides
``alpha_{-1} = theta_0``); ``Q_i`` positive semidefinite (singular, zero); ``A_k`` positive
definite decided exactly.  Each display is checked link by link in exact rationals.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import flint

from oracles.numerics import recursions as RC
from oracles.numerics.exact import qmat, qvec
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed
from theorems.thesis.common.matrix_forgetting import EX, H_PROP3, few, fro2, prop3_cases

SEC = {"chapter": 6, "section": "6.3", "label": "Proposition 3"}
CASES = prop3_cases()


def _seq(inputs: Mapping[str, Any]) -> dict[str, list[Any]]:
    """A_k, b_k (k = -1..K-1), theta_k (k = 0..K): index j holds k = j - 1 for A, b, R, alpha."""
    Rs = [qmat(R) for R in inputs["Rs"]]
    al = [qvec(a) for a in inputs["alphas"]]
    phis = [qmat(x) for x in inputs["phis"]]
    ys = [qvec(x) for x in inputs["ys"]]
    Qs = [qmat(x) for x in inputs["Qs"]]
    A, b = [Rs[0]], [-(Rs[0] * al[0])]  # (6.2), (6.6) at k = -1: the empty sums
    th = [qvec(inputs["theta0"])]
    for k in range(len(ys)):
        Ak, bk, _ = RC.prop2_quadratic(EX, phis[: k + 1], ys[: k + 1], Qs[: k + 1], Rs[k + 1], al[k + 1])
        A.append(Ak)
        b.append(bk)
        th.append(-(Ak.solve(bk)))  # (6.4)
    return {"A": A, "b": b, "theta": th, "R": Rs, "alpha": al, "phi": phis, "y": ys, "Q": Qs}


def _rel_prop3(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s = _seq(inputs)
    tot = flint.fmpq(0)
    for k in range(len(s["y"])):
        A, th = RC.prop3_step(
            EX,
            s["theta"][k],
            s["A"][k],
            s["phi"][k],
            s["y"][k],
            s["Q"][k],
            s["R"][k + 1],
            s["alpha"][k + 1],
            s["R"][k],
            s["alpha"][k],
        )
        tot += fro2(A - s["A"][k + 1]) + fro2(th - s["theta"][k + 1])
    return Measure(margin=tot, test="==0", quantities={"K": len(s["y"])})


R_P3 = Relation(
    "6.8-6.9",
    "A_k = A_{k-1} + phi_k^T Q_k phi_k + R_k - R_{k-1} (6.8) and theta_{k+1} = theta_k + A_k^{-1} phi_k^T Q_k (y_k - "
    "phi_k theta_k) + A_k^{-1}[R_k(alpha_k - theta_k) - R_{k-1}(alpha_{k-1} - theta_k)] (6.9), theta_{k+1} the "
    "minimiser of (6.1), for every k",
    _rel_prop3,
    trust="exact rational arithmetic",
)


claim(
    "ch6.prop3.theorem", **SEC, equations=("(6.8)", "(6.9)"), kind="proposition", form="identity",
    statement="Under the notation and assumptions of Proposition 2, let theta_0 in R^n and define R_{-1} in R^{n x n} "
    "and alpha_{-1} in R^n such that R_{-1}(alpha_{-1} - theta_0) = 0. Then, for all k >= 0, A_k = A_{k-1} + phi_k^T Q_k "
    "phi_k + R_k - R_{k-1} (6.8), theta_{k+1} = theta_k + A_k^{-1} phi_k^T Q_k (y_k - phi_k theta_k) + A_k^{-1}[R_k(alpha_k "
    "- theta_k) - R_{k-1}(alpha_{k-1} - theta_k)] (6.9).",
    reading="A_{-1} = R_{-1} ((6.2) at k = -1, as the proof says); theta_k for k >= 1 is the minimiser (6.3) of J_{k-1}.",
    uses=("ch6.prop2.theorem", "ch6.prop3.proof"), hypotheses=H_PROP3, checks=[Fuzzed(R_P3, CASES)],
    title="Proposition 3: the recursion (6.8)-(6.9) for the minimisers of (6.1).",
    notes="Exact, up to 4 steps: the minimisers from Proposition 2 against (6.8)-(6.9) (oracles.numerics.recursions.prop3_step); R_k singular and indefinite, R_{-1} singular with alpha_{-1} != theta_0.",
)


def _links(inputs: Mapping[str, Any]) -> dict[str, Any]:
    s = _seq(inputs)
    R, al, A, b, th = s["R"], s["alpha"], s["A"], s["b"], s["theta"]
    phi, y, Q = s["phi"], s["y"], s["Q"]
    out: dict[str, Any] = {}
    # k = 0: the A chain and the theta chain
    P0 = phi[0].transpose() * Q[0] * phi[0]
    a0 = [P0 + R[1], R[0] + P0 + R[1] - R[0], A[0] + P0 + R[1] - R[0]]
    out["A_0 chain"] = [fro2(A[1] - a0[0])] + [fro2(a0[i] - a0[i + 1]) for i in range(2)]
    Ai = A[1].inv()
    t0 = th[0]
    T = [
        -(Ai * b[1]),
        Ai * (phi[0].transpose() * Q[0] * y[0] + R[1] * al[1]),
        Ai * (phi[0].transpose() * Q[0] * y[0] + P0 * t0 - P0 * t0 + R[1] * al[1]),
        Ai * (P0 * t0 + R[1] * t0) + Ai * phi[0].transpose() * Q[0] * (y[0] - phi[0] * t0) + Ai * R[1] * (al[1] - t0),
        t0
        + Ai * phi[0].transpose() * Q[0] * (y[0] - phi[0] * t0)
        + Ai * R[1] * (al[1] - t0)
        - Ai * R[0] * (al[0] - t0),
    ]
    out["theta_1 chain"] = [fro2(th[1] - T[0])] + [fro2(T[i] - T[i + 1]) for i in range(len(T) - 1)]
    out["A_k chain"], out["b_k recursion"], out["theta_{k+1} chain"] = [], [], []
    for k in range(1, len(y)):
        j = k + 1  # index of k in A, b, R, alpha
        Pk = phi[k].transpose() * Q[k] * phi[k]
        S = sum(
            (phi[i].transpose() * Q[i] * phi[i] for i in range(k)), flint.fmpq_mat(len(t0.entries()), len(t0.entries()))
        )
        ak = [S + Pk + R[j], A[j - 1] - R[j - 1] + Pk + R[j]]
        out["A_k chain"].append([fro2(A[j] - (S + Pk + R[j])), fro2(ak[0] - ak[1])])
        out["b_k recursion"].append(
            fro2(b[j] - (b[j - 1] - phi[k].transpose() * Q[k] * y[k] + R[j - 1] * al[j - 1] - R[j] * al[j]))
        )
        Ai = A[j].inv()
        tk = th[k]
        Qy = phi[k].transpose() * Q[k] * y[k]
        Ra = R[j] * al[j] - R[j - 1] * al[j - 1]
        e = phi[k].transpose() * Q[k] * (y[k] - phi[k] * tk)
        U = [
            -(Ai * b[j]),
            -(Ai * (b[j - 1] - Qy + R[j - 1] * al[j - 1] - R[j] * al[j])),
            -(Ai * (b[j - 1] - Qy + Pk * tk - Pk * tk)) - Ai * (R[j - 1] * al[j - 1] - R[j] * al[j]),
            -(Ai * (b[j - 1] - Pk * tk)) + Ai * e + Ai * Ra,
            Ai * (A[j - 1] * tk + Pk * tk) + Ai * e + Ai * Ra,
            Ai * (A[j - 1] + Pk + R[j] - R[j - 1]) * tk + Ai * e + Ai * Ra - Ai * (R[j] - R[j - 1]) * tk,
            tk + Ai * e + Ai * (R[j] * (al[j] - tk) - R[j - 1] * (al[j - 1] - tk)),
        ]
        out["theta_{k+1} chain"].append([fro2(th[k + 1] - U[0])] + [fro2(U[i] - U[i + 1]) for i in range(len(U) - 1)])
    return out


def _rel_links(which: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        L = _links(inputs)[which]
        rows = L if (L and isinstance(L[0], list)) else [L]
        if not rows or not rows[0]:
            return Measure(outside="no step k >= 1 in the data (one measurement)", test="==0")
        per_link = [sum(r[i] for r in rows) for i in range(len(rows[0]))]
        q = {f"link {i} residual": v for i, v in enumerate(per_link)}
        return Measure(margin=sum(per_link), test="==0", quantities=q)

    return fn


R_PROOF = [
    Relation(
        "proof.A_0",
        "A_0 = phi_0^T Q_0 phi_0 + R_0 = R_{-1} + phi_0^T Q_0 phi_0 + R_0 - R_{-1} = A_{-1} + phi_0^T Q_0 phi_0 + R_0 - R_{-1}",
        _rel_links("A_0 chain"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "proof.theta_1",
        "theta_1 = -A_0^{-1} b_0 = A_0^{-1}(phi_0^T Q_0 y_0 + R_0 alpha_0) = A_0^{-1}(phi_0^T Q_0 y_0 + phi_0^T Q_0 phi_0 "
        "theta_0 - phi_0^T Q_0 phi_0 theta_0 + R_0 alpha_0) = A_0^{-1}(phi_0^T Q_0 phi_0 theta_0 + R_0 theta_0) + A_0^{-1} "
        "phi_0^T Q_0 (y_0 - phi_0 theta_0) + A_0^{-1} R_0 (alpha_0 - theta_0) = theta_0 + ... - A_0^{-1} R_{-1} (alpha_{-1} "
        "- theta_0)",
        _rel_links("theta_1 chain"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "proof.A_k",
        "A_k = sum_{i=0}^k phi_i^T Q_i phi_i + R_k = sum_{i=0}^{k-1} ... + phi_k^T Q_k phi_k + R_k = A_{k-1} - R_{k-1} + "
        "phi_k^T Q_k phi_k + R_k (k >= 1)",
        _rel_links("A_k chain"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "proof.b_k",
        "b_k = b_{k-1} - phi_k^T Q_k y_k + R_{k-1} alpha_{k-1} - R_k alpha_k (k >= 1)",
        _rel_links("b_k recursion"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "proof.theta_k+1",
        "theta_{k+1} = -A_k^{-1} b_k = ... (the six links of the printed chain, using A_{k-1} theta_k = -b_{k-1}) = "
        "theta_k + A_k^{-1} phi_k^T Q_k (y_k - phi_k theta_k) + A_k^{-1}[R_k(alpha_k - theta_k) - R_{k-1}(alpha_{k-1} - "
        "theta_k)] (k >= 1)",
        _rel_links("theta_{k+1} chain"),
        trust="exact rational arithmetic",
    ),
]

CASES_LONG = prop3_cases(K=(2, 4))


claim(
    "ch6.prop3.proof", **SEC, equations=("(6.2)", "(6.6)", "(6.8)", "(6.9)"), kind="proof step", form="identity",
    statement="Proof of Proposition 3: since A_{-1} = R_{-1}, the displays for k = 0 (A_0 and theta_1, with Lemma 9) "
    "and, for k >= 1, A_k = ... = A_{k-1} - R_{k-1} + phi_k^T Q_k phi_k + R_k, b_k = b_{k-1} - phi_k^T Q_k y_k + "
    "R_{k-1} alpha_{k-1} - R_k alpha_k, and the chain from theta_{k+1} = -A_k^{-1} b_k to (6.9).",
    uses=("ch6.prop2.theorem", "ch6.appendix.lemma9"), hypotheses=H_PROP3,
    checks=[
        Fuzzed(r, CASES if r.name in ("proof.A_0", "proof.theta_1") else CASES_LONG, examples=few) for r in R_PROOF
    ],
    title="Every display of the proof of Proposition 3, link by link.",
    notes="Each link of each chain exactly (the residual of every link reported); the singular R_k and R_{-1} of the strategies.",
)
