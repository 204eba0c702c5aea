"""The claims of chapter 7: every result of the chapter has a claim, and the machinery they share
(theorems.thesis.ch7._excitation) does what the claims say -- the sequence X that refutes Proposition 4, the
kernel evidence, the constructions of Theorems 11 and 12 on prefixes, witnesses that replay and refuse edits."""

from __future__ import annotations

import json
from fractions import Fraction

import flint
import pytest

from theorems.engine import load_all, run_claims
from theorems.engine.budget import Context, budget_named
from theorems.engine.witness import replay
from theorems.thesis.ch7 import _excitation as X

REG = load_all()

#: issue 11, item 6: the chapter's results, each with (at least) this claim
REQUIRED = [
    "ch7.stability.definition5",
    "ch7.stability.definition6",
    "ch7.stability.theorem8",
    "ch7.rls.proposition4",
    "ch7.rls.proposition4.proof.7-14",
    "ch7.pe.definition7",
    "ch7.pe.theorem9",
    "ch7.pe.theorem9.proof.attractivity",
    "ch7.pe.proposition5",
    "ch7.pe.example1",
    "ch7.gas.theorem10",
    "ch7.gpe.definition8",
    "ch7.gpe.definition9",
    "ch7.gpe.one-over-k-squared",
    "ch7.gpe.gpe2-example",
    "ch7.gpe.gpe2-example.display",
    "ch7.wpe.bip",
    "ch7.wpe.definition10",
    "ch7.wpe.pe-implies-wpe",
    "ch7.wpe.pulse-example",
    "ch7.theorem11.wpe-iff-715",
    "ch7.theorem11.proof.7-16",
    "ch7.oresme.definition11",
    "ch7.oresme.proposition6",
    "ch7.oresme.definition12",
    "ch7.oresme.lemma10",
    "ch7.theorem12.wpe-iff-meop",
    "ch7.theorem12.proof.grouping",
    "ch7.theorem12.proof.bip-choice",
    "ch7.corollaries.corollary3",
    "ch7.corollaries.corollary4",
    "ch7.corollaries.variable-alpha-example",
    "ch7.corollaries.proposition7",
    "ch7.corollaries.corollary5",
]


def test_every_result_of_chapter_7_has_a_claim():
    missing = [c for c in REQUIRED if c not in REG]
    assert not missing


def test_the_sequence_x_is_pe_and_its_one_step_growth_is_unbounded():
    """Proposition 4's counterexample: stage j multiplies the error by about 4^j / 2, and every two steps hold a
    term >= I (Definition 7 with N = 1, alpha = 1)."""
    S, stages = X.x_stages(cap=12)
    assert X.pe_window_ok(S, 1, flint.fmpq(1))
    for j, (k0, k, r2) in enumerate(stages, start=1):
        assert (k0, k) == (2 * j - 1, 2 * j)
        assert r2 >= flint.fmpq(4**j - 2, 2) ** 2 * flint.fmpq(1, 2)  # growth^2 >= (4^j/2 - 1)^2 / 2
    rel = X.uniform_relation("u", "u")
    for C in (1, 10, 10**6, 10**12):
        m = rel.fn(None, {"C": C})
        assert m.margin < 0 and m.quantities["C"] == C


def test_kernel_evidence_proves_what_holds_and_refutes_what_does_not():
    ctx = Context(budget=budget_named("quick"), claim_id="test")
    harmonic = X.scalar_spec("harmonic", "1/(k+1)", p=1)
    evs = list(X.Certified(harmonic, "PE", False).evidence(ctx))
    assert evs[0].method == "symbolic" and evs[0].scope == "universal" and evs[0].outcome == "holds"
    assert evs[1].method == "fuzz" and evs[1].statement == evs[0].statement and evs[1].outcome == "holds"
    src = X.Certified(harmonic, "7.15", False, quick=False)
    ctx = Context(budget=budget_named("quick"), claim_id="test", relations={r.name: r for r in src.relations})
    (ev,) = src.evidence(ctx)
    assert ev.outcome == "fails" and ev.witness is not None and ev.witness.inputs == {"a": "1", "p": "1", "repeat": "1"}


def test_kernel_methods_follow_the_certificates_trust():
    assert X.kernel_method(["exact", "exact-period", "symbolic"]) == "symbolic"
    assert X.kernel_method(["arb", "symbolic"]) == "certified"
    assert X.kernel_method(["exact-period"]) == "exact"


def test_theorem_11_construction_gives_consecutive_windows_above_eps():
    from theorems.thesis.ch7 import theorem11 as T11  # the module's construction, exercised directly

    S = [X.mat([[1, 0], [0, Fraction(1, 4)]]), X.mat([[0, 0], [0, 1]])] * 8
    wins = T11.construction(S, flint.fmpq(1))
    assert wins and wins[0][0] == 0
    for (_, c, _, _), (a2, _, _, _) in zip(wins, wins[1:]):
        assert a2 == c + 1
    for a, c, _, _ in wins:
        W = X.window(S, a, c)
        assert X.psd_exact(W - X.eye(2))


def test_theorem_12_printed_grouping_fails_where_the_corrected_one_works():
    from theorems.thesis.ch7 import theorem12 as T12

    lams = [flint.fmpq(0)] + [flint.fmpq(1)] * 8  # S = (0, 1, 1, ...), singleton BIP
    _, printed = T12.grouping(lams, printed=True)
    groups, corrected = T12.grouping(lams, printed=False)
    assert printed == 0 and corrected == 1 and groups[0] == (0, 1)


@pytest.mark.parametrize(
    "claim_id, edit",
    [
        ("ch7.rls.proposition4", {"C": "0"}),
        ("ch7.wpe.remark-positivity", {"c": "0"}),
        ("ch7.gpe.one-over-k-squared", {"k": "1/2"}),
    ],
)
def test_chapter_7_witnesses_replay_and_refuse_edits_outside_the_hypotheses(tmp_path, claim_id, edit):
    rep = run_claims([REG.get(claim_id)], budget="quick", witness_dir=tmp_path)
    (path,) = rep.get(claim_id).witnesses
    assert replay(path, REG).stands
    doc = json.loads(open(path).read())
    doc["inputs"].update(edit)
    bad = tmp_path / "edited.json"
    bad.write_text(json.dumps(doc))
    res = replay(bad, REG)
    assert not res.stands and "outside hypothesis" in res.message


def test_a_correct_reading_is_never_refuted():
    """The corrected forms of the printed findings hold (a spot check of the cheap ones)."""
    ids = [
        "ch7.gpe.gpe2-example.display.corrected",
        "ch7.corollaries.variable-alpha-bip.corrected",
        "ch7.gpe.one-over-k-squared.corrected",
    ]
    rep = run_claims([REG.get(i) for i in ids], budget="quick", witness_dir=None)
    assert all(rep.get(i).own_verdict in ("proved", "certified", "supported") for i in ids)
