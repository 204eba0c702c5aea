"""The verdict engine itself, on a private registry of toy claims whose truth is known.

Each test runs the checks for real and asserts what the engine decided from their evidence.
"""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.engine import sources as checks
from theorems.engine.claims import ClaimError, Registry, claim
from theorems.engine.evidence import Evidence, claim_verdict
from theorems.engine.report import render, to_json
from theorems.engine.run import run_claims
from theorems.engine.symbolic import Statement
from theorems.engine.witness import WitnessError, read_witness, replay

x = sp.Symbol("x", real=True)
H = (("x > 0", x > 0), ("x < 1", x < 1))
FALSE = Statement("square-ge", "x^2 >= x", (x,), H, x**2 >= x)
TRUE = Statement("square-lt", "x^2 < x", (x,), H, x**2 < x)
STEP = Statement("step", "x + 1 > 2", (x,), H, x + 1 > 2)
IDENTITY = Statement("identity", "(x+1)^2 = x^2 + 2x + 1", (x,), H, sp.Eq((x + 1) ** 2, x**2 + 2 * x + 1))
UNIT = st.fixed_dictionaries({"x": S.interval(0, 1)})


def toy_registry() -> Registry:
    reg = Registry()

    def decl(cid, stmt_, kind="lemma", uses=(), rels=None):
        def declare_with(check):  # a toy claim whose evidence a function computes
            claim(
                cid,
                chapter=0,
                section="0.1",
                label="Toy",
                equations=("(0.1)",),
                kind=kind,
                form="inequality",
                statement=stmt_.text if stmt_ else "nothing",
                uses=uses,
                relations=checks.statement_relations(stmt_) if stmt_ else (),
                checks=[checks.Computed(check)],
                registry=reg,
            )
            return check

        return declare_with

    @decl("ch0.toy.false", FALSE)
    def _false(ctx):
        yield from checks.prove_and_fuzz(ctx, FALSE, UNIT)

    @decl("ch0.toy.true", TRUE)
    def _true(ctx):
        yield from checks.prove_and_fuzz(ctx, TRUE, UNIT)

    @decl("ch0.toy.step", STEP, kind="proof step")
    def _step(ctx):
        yield from checks.prove_and_fuzz(ctx, STEP, UNIT)

    @decl("ch0.toy.theorem", TRUE, kind="theorem", uses=("ch0.toy.step",))
    def _theorem(ctx):
        yield from checks.prove_and_fuzz(ctx, TRUE, UNIT)

    @decl("ch0.toy.example", TRUE, kind="example")
    def _example(ctx):
        yield checks.given(ctx, TRUE, {"x": Fraction(3, 2)}, what="x = 3/2")

    @decl("ch0.toy.unchecked", None)
    def _unchecked(ctx):
        return iter(())

    @decl("ch0.toy.unquickchecked", TRUE)
    def _unquickchecked(ctx):
        from theorems.engine.decision import z3_prove

        yield z3_prove(TRUE, timeout_ms=5000)[0]

    @decl("ch0.toy.identity", IDENTITY)
    def _identity(ctx):
        yield from checks.prove_and_fuzz(ctx, IDENTITY, UNIT)

    @decl("ch0.toy.raises", None)
    def _raises(ctx):
        raise RuntimeError("boom")
        yield

    return reg


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    reg = toy_registry()
    wd = tmp_path_factory.mktemp("witnesses")
    return reg, run_claims(list(reg), budget="quick", seed=1, witness_dir=wd), wd


def test_a_false_claim_is_refuted_and_its_witness_replays(run):
    reg, rep, _ = run
    r = rep.get("ch0.toy.false")
    assert r.verdict == "refuted"
    assert r.witnesses, "a refutation must come with a witness file"
    for path in r.witnesses:
        res = replay(path, reg)
        assert res.stands, res.message
        raw, inputs = read_witness(path)
        assert 0 < inputs["x"] < 1 and inputs["x"] ** 2 < inputs["x"]  # the witness really violates x^2 >= x


def test_a_true_claim_is_not_refuted_and_its_proof_was_quick_checked(run):
    _, rep, _ = run
    r = rep.get("ch0.toy.true")
    assert r.verdict == "proved"
    methods = {e.method: e for e in r.evidence}
    assert methods["decision"].verdict == "proved" and methods["fuzz"].verdict == "supported"
    assert methods["fuzz"].cases and methods["fuzz"].cases > 0 and methods["fuzz"].best_target is not None


def test_an_identity_is_proved_symbolically(run):
    _, rep, _ = run
    r = rep.get("ch0.toy.identity")
    assert r.verdict == "proved"
    assert any(e.method == "symbolic" and e.verdict == "proved" for e in r.evidence)


def test_a_refuted_proof_step_gives_its_theorem_a_proof_gap(run):
    _, rep, _ = run
    assert rep.get("ch0.toy.step").verdict == "refuted"
    t = rep.get("ch0.toy.theorem")
    # its own evidence proves it, but a claim is no stronger than what it uses
    assert t.own_verdict == "proved" and t.verdict == "supported" and t.proof_gap == ("ch0.toy.step",)
    assert to_json(rep)["summary"]["proof_gaps"] >= 1


def test_given_numbers_that_break_the_hypotheses_are_inapplicable(run):
    _, rep, _ = run
    r = rep.get("ch0.toy.example")
    assert r.verdict == "inapplicable"
    assert r.evidence[0].hypothesis == "x < 1"


def test_no_evidence_is_unchecked(run):
    _, rep, _ = run
    assert rep.get("ch0.toy.unchecked").verdict == "unchecked"


def test_a_proof_without_quick_check_is_an_error_not_a_verdict(run):
    _, rep, _ = run
    r = rep.get("ch0.toy.unquickchecked")
    assert r.verdict == "error" and "quick-checked" in r.errors[0]


def test_a_check_that_raises_is_an_error(run):
    _, rep, _ = run
    r = rep.get("ch0.toy.raises")
    assert r.verdict == "error" and "boom" in r.errors[0]


def test_refutation_without_witness_is_an_error():
    ev = Evidence("fuzz", "fails", "no witness", trusts=("test",), statement="s")
    assert claim_verdict([ev])[0] == "error"


def test_proof_and_refutation_of_one_statement_is_an_error():
    from theorems.engine.evidence import Witness

    w = Witness("ch0.a.b", "s", "s", {"x": "1"}, ">0", "-1")
    evs = [
        Evidence("decision", "holds", "p", scope="universal", trusts=("z3",), statement="s"),
        Evidence("fuzz", "holds", "f", trusts=("h",), statement="s"),
        Evidence("fuzz", "fails", "r", trusts=("h",), statement="s", witness=w),
    ]
    assert claim_verdict(evs)[0] == "error"


def test_evidence_must_state_its_trust_base():
    with pytest.raises(ValueError):
        Evidence("fuzz", "holds", "no trust")


def test_json_report_schema(run):
    _, rep, _ = run
    doc = json.loads(render(rep, "json"))
    assert doc["schema"] == "ltf-report/1"
    assert set(doc["summary"]) >= {"total", "verdicts", "proof_gaps", "witnesses", "elapsed"}
    assert doc["summary"]["total"] == len(doc["claims"])
    for c in doc["claims"]:
        assert set(c) >= {"id", "ref", "kind", "statement", "uses", "corrects", "verdict", "evidence", "witness"}
        assert set(c["ref"]) == {"chapter", "section", "label", "equations"}
        assert isinstance(c["ref"]["equations"], list)
        assert c["verdict"] in ("proved", "certified", "supported", "refuted", "inapplicable", "unchecked", "error")
        for e in c["evidence"]:
            assert set(e) >= {"method", "verdict", "summary", "trusts", "scope"}
            assert e["trusts"], "every evidence states its trust base"
        if c["verdict"] == "refuted":
            assert c["witness"] and c["witness"]["file"]


@pytest.mark.parametrize("fmt", ["table", "md", "junit"])
def test_other_formats_render(run, fmt):
    _, rep, _ = run
    text = render(rep, fmt)
    assert "ch0.toy.false" in text


def _write(tmp_path, doc):
    p = tmp_path / "w.json"
    p.write_text(json.dumps(doc))
    return p


def test_witness_files_are_parsed_by_an_explicit_grammar(run, tmp_path):
    reg, rep, _ = run
    path = rep.get("ch0.toy.false").witnesses[0]
    good = json.loads(open(path).read())
    bad_inputs = dict(good, inputs={"x": "__import__('os').system('true')"})
    with pytest.raises(WitnessError):
        replay(_write(tmp_path, bad_inputs), reg)
    with pytest.raises(WitnessError):
        replay(_write(tmp_path, dict(good, claim="ch0.toy.nonexistent")), reg)
    with pytest.raises(WitnessError):
        replay(_write(tmp_path, dict(good, module="os")), reg)
    with pytest.raises(WitnessError):
        replay(_write(tmp_path, dict(good, relation="not-a-relation")), reg)
    with pytest.raises(WitnessError):
        replay(_write(tmp_path, dict(good, inputs={"x": 0.5})), reg)  # floats are not exact strings


def test_a_tampered_witness_does_not_stand(run, tmp_path):
    reg, rep, _ = run
    good = json.loads(open(rep.get("ch0.toy.false").witnesses[0]).read())
    res = replay(_write(tmp_path, dict(good, inputs={"x": "2"})), reg)  # outside the hypotheses
    assert not res.stands and "hypothesis" in res.message
    # a true claim's relation on a valid input: the "refutation" does not stand
    fake = dict(good, claim="ch0.toy.true", relation="square-lt", inputs={"x": "1/3"})
    assert not replay(_write(tmp_path, fake), reg).stands


def test_claim_declarations_are_validated():
    reg = Registry()
    with pytest.raises(ClaimError):
        claim("bad id", chapter=3, section="3", label="x", kind="theorem", form="identity", statement="s", registry=reg)
    with pytest.raises(ClaimError):
        claim(
            "ch3.a.b",
            chapter=3,
            section="3",
            label="x",
            kind="conjecture",
            form="identity",
            statement="s",
            registry=reg,
        )


def test_printed_numbers_claim_the_digits_printed():
    from theorems.engine.sources import Printed

    p = Printed.parse("1.011e4")
    assert p.value == 10110 and p.half_ulp == 5 and p.digits == 4
    assert Printed.parse("1.011 x 10^4").value == 10110
    q = Printed.parse("0.0321")
    assert q.half_ulp == Fraction(1, 20000) and q.digits == 3
    assert Printed.parse("0.001").interval() == (Fraction(1, 2000), Fraction(3, 2000))
    with pytest.raises(ValueError):
        Printed.parse("1e4; import os")


def test_huge_exact_rationals_are_reported_as_rounded_decimals():
    # Python refuses int -> str beyond 4300 digits; a margin of that size must still be reported.
    from fractions import Fraction

    from oracles.numerics.exact import parse_exact
    from theorems.engine.numeric import to_str

    assert to_str(Fraction(-3, 7)) == "-3/7"
    big = Fraction(10**6000 + 1, 3)
    text = to_str(big, 20)
    assert text.startswith("3.333333333333333333") and text.endswith("e+5999")
    assert abs(parse_exact(text) / big - 1) < Fraction(1, 10**18)


# ---- the soundness rules: hypotheses, unjustified, ill-formed, roll-up, variants --------------------
def _rules_registry() -> Registry:
    from theorems.engine.claims import Measure, Relation, hypothesis
    from theorems.engine.sources import Fuzzed

    reg = Registry()
    common = dict(chapter=0, section="0.2", label="Rules", registry=reg)

    def square_ge(b, inputs):  # x^2 >= x: false on (0, 1), true on [1, oo)
        v = b.num(inputs["x"])
        return Measure(margin=v * v - v, test=">=0")

    R_SQ = Relation("square-ge", "x^2 >= x", square_ge)

    @hypothesis("x >= 1", "the claim is about x >= 1")
    def at_least_one(b, inputs):
        return Measure(margin=b.num(inputs["x"]) - 1, test=">=0")

    anywhere = st.fixed_dictionaries({"x": S.interval(0, 4)})

    claim(
        "ch0.rules.hyp",
        kind="lemma",
        form="inequality",
        statement="x >= 1 implies x^2 >= x",
        hypotheses=[at_least_one],
        checks=[Fuzzed(R_SQ, anywhere)],
        **common,
    )

    claim(
        "ch0.rules.nohyp",
        kind="lemma",
        form="inequality",
        statement="x^2 >= x on (0, 4)",
        checks=[Fuzzed(R_SQ, anywhere)],
        **common,
    )

    def shape(b, inputs):
        return Measure(margin=b.num(int(inputs["n"]) - 1), test="==0")

    R_SHAPE = Relation("conformable", "cols = rows", shape)

    claim(
        "ch0.rules.formula",
        kind="definition",
        form="well-formed",
        statement="A phi is defined",
        checks=[Fuzzed(R_SHAPE, st.fixed_dictionaries({"n": st.integers(1, 3)}))],
        **common,
    )

    claim(
        "ch0.rules.rests",
        kind="theorem",
        form="inequality",
        statement="a bound on A phi",
        uses=("ch0.rules.formula",),
        checks=[Fuzzed(R_SQ, st.fixed_dictionaries({"x": S.interval(1, 4)}))],
        **common,
    )

    def one_minus_x(b, inputs):  # the justification "x^2 <= x" of a true display x^2 >= 0
        v = b.num(inputs["x"])
        return Measure(margin=v - v * v, test=">=0")

    R_J = Relation("termwise", "x^2 <= x termwise", one_minus_x)

    def square_nonneg(b, inputs):
        v = b.num(inputs["x"])
        return Measure(margin=v * v, test=">=0")

    R_D = Relation("display", "x^2 >= 0", square_nonneg)

    claim(
        "ch0.rules.unjustified",
        kind="proof step",
        form="inequality",
        statement="x^2 >= 0 since x^2 <= x",
        checks=[Fuzzed(R_D, anywhere), Fuzzed(R_J, anywhere, role="justification")],
        **common,
    )

    def _capped(ctx):
        """x = 2, decided."""
        yield checks.given(ctx, R_SQ, {"x": 2}, what="x = 2", statement=R_SQ.name)

    claim(
        "ch0.rules.capped",
        kind="theorem",
        form="inequality",
        statement="uses a supported step",
        uses=("ch0.rules.hyp",),
        checks=[checks.Computed(_capped)],
        **common,
    )

    claim(
        "ch0.rules.variant",
        kind="example",
        form="inequality",
        statement="x^2 >= x for a threshold we chose",
        variant="a threshold the thesis does not print",
        checks=[Fuzzed(R_SQ, anywhere)],
        **common,
    )

    return reg


@pytest.fixture(scope="module")
def rules(tmp_path_factory):
    reg = _rules_registry()
    wd = tmp_path_factory.mktemp("witnesses-rules")
    return reg, run_claims(list(reg), budget="quick", seed=0, witness_dir=wd)


def test_a_witness_satisfies_the_claims_hypotheses(rules):
    _, rep = rules
    assert rep.get("ch0.rules.hyp").verdict == "supported"  # no counterexample with x >= 1
    assert rep.get("ch0.rules.nohyp").verdict == "refuted"  # the same relation fails on (0, 1)


def test_replay_refuses_a_witness_edited_to_leave_the_hypotheses(rules, tmp_path):
    reg, rep = rules
    from theorems.engine.witness import hypotheses_broken

    (w,) = rep.get("ch0.rules.nohyp").witnesses
    raw = json.loads(open(w).read())
    raw["claim"] = "ch0.rules.hyp"  # the same relation, but under the hypothesis x >= 1
    edited = tmp_path / "edited.json"
    edited.write_text(json.dumps(raw))
    res = replay(edited, reg)
    assert not res.stands and "outside hypothesis x >= 1" in res.message
    assert hypotheses_broken(reg.get("ch0.rules.hyp"), raw["relation"], read_witness(edited)[1]) == ["x >= 1"]


def test_a_formula_that_does_not_typecheck_is_ill_formed_and_so_is_what_rests_on_it(rules):
    _, rep = rules
    f, r = rep.get("ch0.rules.formula"), rep.get("ch0.rules.rests")
    assert f.verdict == f.own_verdict == "ill-formed" and f.finding
    assert r.verdict == "ill-formed" and r.rests_on == ("ch0.rules.formula",) and r.own_verdict == "supported"
    assert not r.finding  # the finding is the formula, not each claim resting on it


def test_a_true_display_with_a_failing_justification_is_unjustified(rules):
    _, rep = rules
    u = rep.get("ch0.rules.unjustified")
    assert u.verdict == "unjustified" and u.finding
    assert any(e.role == "justification" and e.verdict == "refuted" for e in u.evidence)


def test_a_claim_is_no_stronger_than_what_it_uses(rules):
    _, rep = rules
    c = rep.get("ch0.rules.capped")
    assert c.own_verdict == "certified" and c.verdict == "supported"  # it uses a supported claim


def test_a_variant_may_fail_but_is_never_a_finding(rules):
    _, rep = rules
    v = rep.get("ch0.rules.variant")
    assert v.verdict == "refuted" and not v.finding
    doc = to_json(rep)
    assert doc["summary"]["variants"]["refuted"] == 1
    assert "ch0.rules.variant" not in {r.claim.id for r in rep.findings()}
    assert doc["summary"]["findings"]["refuted"] == sum(1 for r in rep.findings() if r.verdict == "refuted")


def test_unjustified_without_statement_evidence_is_an_error():
    ev = Evidence("fuzz", "fails", "j", trusts=("t",), statement="j", role="justification", witness=None)
    assert claim_verdict([ev])[0] == "error"
