"""Searching for refutations: hypothesis drives a relation, Arb decides every case.

:func:`fuzz` draws exact inputs from a hypothesis strategy, decides the relation on each with
:func:`theorems.engine.numeric.decide` (so a case *holds* or *fails* rigorously, never "within a
tolerance"), steers the search with ``hypothesis.target`` toward the smallest slack (the margin
divided by the size of the two sides), and on a certified failure lets hypothesis shrink it to a
small witness.  Cases outside the hypotheses of the relation are discarded and counted.

Generation is reproducible: a claim's cases depend on the run's seed and the claim alone, not on
the other claims or modules loaded in the process (hypothesis's pool of constants mined from local
modules is emptied, see :func:`oracles.generation.reproducible_generation`), so ``ltf verify --claim ID``
meets the same cases as the full run.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from hypothesis import HealthCheck, Phase, given, seed, settings, target
from hypothesis import strategies as st
from hypothesis.errors import Flaky

from oracles.generation import reproducible_generation
from theorems.engine.budget import Context
from theorems.engine.claims import Relation
from theorems.engine.evidence import Evidence, Witness
from theorems.engine.numeric import decide, input_strings

__all__ = ["fuzz", "shrink", "check_given", "witness_from"]


class _Found(Exception):
    def __init__(self, inputs: Mapping[str, Any]):
        super().__init__("counterexample")
        self.inputs = inputs


def witness_from(
    claim_id: str, rel: Relation, inputs: Mapping[str, Any], *, found_by: str, max_prec: int = 4096
) -> Witness | None:
    """Re-decide ``rel`` at high precision; a :class:`Witness` if the failure is certified."""
    d = decide(rel, inputs, start_prec=256, max_prec=max_prec, refine_equalities=True)
    if d.status != "fails":
        return None
    return Witness(
        claim=claim_id,
        relation=rel.name,
        text=rel.text,
        inputs=input_strings(inputs),
        test=d.test,
        margin=d.margin,
        radius=d.radius,
        quantities=dict(d.quantities),
        backend=d.backend,
        precision_bits=d.precision_bits,
        found_by=found_by,
    )


def _size(v: Any) -> int:
    """A complexity of exact inputs: bits of numerators and denominators, plus one per leaf."""
    if isinstance(v, list | tuple):
        return 1 + sum(_size(x) for x in v)
    if isinstance(v, Mapping):
        return sum(_size(x) for x in v.values())
    if isinstance(v, bool):
        return 1
    if isinstance(v, int):
        return 1 + abs(v).bit_length()
    if isinstance(v, Fraction):
        return 1 + abs(v.numerator).bit_length() + v.denominator.bit_length()
    return 1


def _simpler_numbers(q: Any) -> list[Any]:
    """Candidates for one exact number, simplest first, each strictly simpler than ``q``."""
    if isinstance(q, bool) or not isinstance(q, int | Fraction):
        return []
    f = Fraction(q)
    cands: list[Fraction] = [Fraction(0), Fraction(1), Fraction(-1)]
    cands += [Fraction(math.trunc(f)), Fraction(round(f))]
    for d in (2, 4, 16, 256, 2**16):
        cands.append(f.limit_denominator(d))
    if f.denominator == 1 and abs(f.numerator) > 1:
        cands.append(Fraction(f.numerator // 2))
    out: list[Any] = []
    seen: set[Fraction] = set()
    for c in cands:
        if c == f or c in seen or _size(c) >= _size(f):
            continue
        seen.add(c)
        out.append(int(c) if isinstance(q, int) and c.denominator == 1 else c)
    return out


def _paths(v: Any, prefix: tuple = ()) -> list[tuple]:
    if isinstance(v, Mapping):
        return [p for k in sorted(v, key=str) for p in _paths(v[k], (*prefix, k))]
    if isinstance(v, list | tuple):
        return [p for i, x in enumerate(v) for p in _paths(x, (*prefix, i))]
    return [prefix]


def _get(v: Any, path: tuple) -> Any:
    for k in path:
        v = v[k]
    return v


def _set(v: Any, path: tuple, x: Any) -> Any:
    if not path:
        return x
    k, rest = path[0], path[1:]
    if isinstance(v, Mapping):
        out = dict(v)
        out[k] = _set(v[k], rest, x)
        return out
    out_l = list(v)
    out_l[k] = _set(v[k], rest, x)
    return out_l


def _mirror(v: Any, path: tuple) -> tuple | None:
    """The path of the mirrored entry ``(j, i)`` when ``path`` ends at the off-diagonal entry
    ``(i, j)`` of a square symmetric matrix (so that a shrink move keeps it symmetric), else None."""
    if len(path) < 2:
        return None
    i, j = path[-2], path[-1]
    if not (isinstance(i, int) and isinstance(j, int)) or i == j:
        return None
    M = _get(v, path[:-2])
    if not isinstance(M, list | tuple) or not all(isinstance(r, list | tuple) and len(r) == len(M) for r in M):
        return None
    try:
        if any(Fraction(M[a][b]) != Fraction(M[b][a]) for a in range(len(M)) for b in range(a + 1, len(M))):
            return None
    except (TypeError, ValueError):
        return None
    return (*path[:-2], j, i)


def _truncations(inputs: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Drop the last element of every top-level list of the same length at once (sequences of data
    that go together: regressors, measurements, rates), longest lengths first."""
    lengths = sorted({len(v) for v in inputs.values() if isinstance(v, list) and len(v) > 1}, reverse=True)
    out = []
    for n in lengths:
        out.append({k: (v[:-1] if isinstance(v, list) and len(v) == n else v) for k, v in inputs.items()})
    return out


def shrink(
    rel: Relation,
    inputs: Mapping[str, Any],
    *,
    steps: int | None,
    start_prec: int = 128,
    max_prec: int = 1024,
    try_exact: bool = False,
) -> tuple[dict[str, Any], int]:
    """A simpler input on which ``rel`` still certainly fails, found greedily and deterministically.

    Moves, in a fixed order: shorten the sequences that go together, then simplify each number
    (to 0, +-1, its integer part, a nearby rational with a small denominator; an off-diagonal entry of
    a symmetric matrix together with its mirror, so the matrix stays symmetric); a move is kept when the
    relation still certainly fails (inside the relation's and the claim's hypotheses -- an input
    outside them is never a witness) and the input is strictly simpler.  At most ``steps`` candidates
    are decided (unbounded when ``None``).  Returns ``(input, candidates decided)``.
    """
    cur = dict(inputs)
    calls = 0

    def fails(c: Mapping[str, Any]) -> bool:
        nonlocal calls
        calls += 1
        try:
            d = decide(rel, c, start_prec=start_prec, max_prec=max_prec, try_exact=try_exact)
        except (ArithmeticError, ValueError, TypeError, KeyError, IndexError):
            return False
        return d.status == "fails"

    def budget_left() -> bool:
        return steps is None or calls < steps

    improved = True
    while improved and budget_left():
        improved = False
        for cand in _truncations(cur):
            if not budget_left():
                break
            if _size(cand) < _size(cur) and fails(cand):
                cur, improved = cand, True
                break
        if improved:
            continue
        for path in _paths(cur):
            if not budget_left():
                break
            for x in _simpler_numbers(_get(cur, path)):
                if not budget_left():
                    break
                cand = _set(cur, path, x)
                twin = _mirror(cur, path)
                if twin is not None:
                    cand = _set(cand, twin, x)
                if fails(cand):
                    cur, improved = cand, True
                    break
    return cur, calls


def fuzz(
    ctx: Context,
    rel: Relation,
    strategy: st.SearchStrategy[Mapping[str, Any]],
    *,
    statement: str | None = None,
    examples: int | None = None,
    try_exact: bool = False,
    start_prec: int = 128,
    max_prec: int = 1024,
    note: str = "",
    shrink_steps: int | None = None,
) -> Evidence:
    """Fuzz ``rel`` over ``strategy`` (dicts of exact inputs) with the budget of ``ctx``.

    Returns ``Evidence(method="fuzz")``: ``holds`` with the number of decided cases and the best
    (smallest) slack found, or ``fails`` with a certified, shrunk witness.

    ``shrink_steps`` bounds the number of candidates :func:`shrink` decides while simplifying a
    counterexample (default: unbounded); the simplest failing input found is the witness (re-decided
    at high precision like any other).  Search and shrinking are deterministic: the witness depends on
    the seed and the claim only, never on the machine's load or the process.
    """
    t0 = time.perf_counter()
    rel = ctx.guarded(rel)  # the claim's hypotheses come first
    n_examples = int(examples if examples is not None else ctx.budget.examples)
    key = statement or rel.name
    stats = {"holds": 0, "consistent": 0, "undecided": 0, "outside": 0}
    best = [math.inf]
    best_inputs: list[Any] = [None]
    outside_names: dict[str, int] = {}

    @settings(
        max_examples=n_examples,
        deadline=None,
        database=None,
        derandomize=False,
        report_multiple_bugs=False,
        suppress_health_check=list(HealthCheck),
        # no Phase.shrink: hypothesis's shrinker takes a different path from run to run (the same seed
        # gave different witnesses in different processes); the witness is shrunk by shrink() below,
        # a deterministic function of the failing input and the relation
        phases=(Phase.explicit, Phase.generate, Phase.target),
        print_blob=False,
    )
    @seed(ctx.seed_for(f"{ctx.claim_id}:{key}"))
    @given(strategy)
    def run(inputs: Mapping[str, Any]) -> None:
        d = decide(rel, inputs, start_prec=start_prec, max_prec=max_prec, try_exact=try_exact)
        if d.status == "outside":
            stats["outside"] += 1
            outside_names[d.outside or "?"] = outside_names.get(d.outside or "?", 0) + 1
            return
        if d.status == "fails":
            raise _Found(dict(inputs))
        if d.status == "undecided":
            stats["undecided"] += 1
            return
        if d.status == "consistent":  # an equality whose margin ball contains 0
            stats["consistent"] += 1
            return
        stats["holds"] += 1
        if math.isfinite(d.slack):
            target(-d.slack, label="slack")
            if d.slack < best[0]:
                best[0] = d.slack
                best_inputs[0] = dict(inputs)

    found: Mapping[str, Any] | None = None
    try:
        with reproducible_generation():  # a claim's cases depend on its seed, not on what else ran
            run()
    except _Found as exc:
        found = exc.inputs
    except Flaky:  # a failure that did not reproduce on hypothesis's replay: take no chances
        found = None
    shrink_calls = 0
    if found is not None:
        found, shrink_calls = shrink(
            rel, found, steps=shrink_steps, start_prec=start_prec, max_prec=max_prec, try_exact=try_exact
        )
    elapsed = time.perf_counter() - t0
    trusts = (
        f"hypothesis: {n_examples} generated cases (seeded), target steering to the smallest slack",
        f"each case decided with Arb balls from exact inputs ({start_prec}-{max_prec} bits)"
        + (" or exact rationals" if try_exact else ""),
    )
    details: dict[str, Any] = {k: v for k, v in stats.items()}
    if outside_names:
        details["outside_hypotheses"] = outside_names
    if found is not None:
        w = witness_from(
            ctx.claim_id,
            rel,
            found,
            found_by=f"hypothesis search (seed {ctx.seed}), shrunk deterministically ({shrink_calls} candidates)",
        )
        if w is not None:
            return Evidence(
                "fuzz",
                "fails",
                f"{rel.text}: counterexample found after search, margin {w.margin} ({w.test} fails)"
                + (f"; {note}" if note else ""),
                trusts=trusts,
                statement=key,
                witness=w,
                cases=stats["holds"],
                details=details,
                elapsed=elapsed,
            )
        details["uncertified_failure"] = input_strings(found)
    decided = stats["holds"] + stats["consistent"]
    if decided == 0:
        return Evidence(
            "fuzz",
            "inconclusive",
            f"{rel.text}: no case decided ({details})",
            trusts=trusts,
            statement=key,
            cases=0,
            details=details,
            elapsed=elapsed,
        )
    if best_inputs[0] is not None:
        details["closest_case"] = input_strings(best_inputs[0])
    return Evidence(
        "fuzz",
        "holds",
        f"{rel.text}: no counterexample in {decided} decided cases"
        + (f" ({stats['consistent']} equalities within the ball radius)" if stats["consistent"] else "")
        + (f"; smallest slack {best[0]:.3g}" if math.isfinite(best[0]) else "")
        + (f"; {note}" if note else ""),
        trusts=trusts,
        statement=key,
        cases=decided,
        best_target=best[0] if math.isfinite(best[0]) else None,
        details=details,
        elapsed=elapsed,
    )


def check_given(
    ctx: Context,
    rel: Relation,
    inputs: Mapping[str, Any],
    *,
    statement: str | None = None,
    what: str = "",
    expect_outside_ok: bool = False,
    max_prec: int = 4096,
) -> Evidence:
    """Decide ``rel`` on given numbers: Evidence(certified or exact, scope given).

    A failure is a witness at once (the numbers are the ones the thesis prints); an input outside
    the relation's hypotheses gives ``inapplicable`` naming the hypothesis.
    """
    t0 = time.perf_counter()
    rel = ctx.guarded(rel)  # the claim's hypotheses come first
    d = decide(rel, inputs, start_prec=256, max_prec=max_prec, try_exact=True)
    method = "exact" if d.backend == "exact" else "certified"
    trusts = (
        "exact rational arithmetic" if method == "exact" else f"Arb balls at {d.precision_bits} bits from exact inputs",
    )
    key = statement or rel.name
    label = f"{what}: " if what else ""
    el = time.perf_counter() - t0
    if d.status == "outside":
        return Evidence(
            method,
            "inapplicable",
            f"{label}{rel.text}: the numbers break hypothesis {d.outside}",
            scope="given",
            trusts=trusts,
            statement=key,
            hypothesis=d.outside,
            elapsed=el,
        )
    if d.status == "fails":
        w = Witness(
            claim=ctx.claim_id,
            relation=rel.name,
            text=rel.text,
            inputs=input_strings(inputs),
            test=d.test,
            margin=d.margin,
            radius=d.radius,
            quantities=dict(d.quantities),
            backend=d.backend,
            precision_bits=d.precision_bits,
            found_by="the numbers printed in the thesis",
        )
        return Evidence(
            method,
            "fails",
            f"{label}{rel.text} fails, margin {d.margin}",
            scope="given",
            trusts=trusts,
            statement=key,
            witness=w,
            details={"quantities": dict(d.quantities)},
            elapsed=el,
        )
    if d.status in ("undecided", "consistent"):
        return Evidence(
            method,
            "inconclusive",
            f"{label}{rel.text} {d.status} at {d.precision_bits} bits (margin {d.margin} +/- {d.radius})",
            scope="given",
            trusts=trusts,
            statement=key,
            elapsed=el,
        )
    return Evidence(
        method,
        "holds",
        f"{label}{rel.text} holds, margin {d.margin}",
        scope="given",
        trusts=trusts,
        statement=key,
        details={"quantities": dict(d.quantities)},
        elapsed=el,
    )
