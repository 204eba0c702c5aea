"""Untrusted spec and certificate files: hostile expressions are refused fast, before any work, with
one line naming the field; a certificate whose data does not establish its entry is rejected,
naming the entry and the reason; evidence on a prefix is verified but never established."""

from __future__ import annotations

import copy
import json
import time
from fractions import Fraction

import pytest

from oracles.excitation import check_document, decide, document, generate, grammar
from oracles.excitation.certificates import write_document
from oracles.excitation.prefix_evidence import evidence
from oracles.excitation.sequences import ExcitationFormatError, Family, Prefix, from_json
from theorems.app.cli import main as ltf


def family(weight, **kw):
    return {"type": "family", "n": 1, "terms": [{"kind": "smooth", "weight": weight, **kw}]}


HOSTILE = {
    "huge exponent": "2^1000000",
    "huge exponent of k": "(k+1)^(-100000)",
    "tower": "2^(2^k)",
    "k to the k": "k^k",
    "deep nesting": "(" * 200 + "k" + ")" * 200,
    "unary chain": "-" * 300 + "k",
    "unknown function": "exp(k)",
    "python": "__import__('os').system('true')",
    "attribute": "k.real",
    "long text": "k+" * 2000 + "1",
    "long number": "1" * 500,
    "big rate": "2^(100000*k)",
    "other variable": "m + 1",
}


@pytest.mark.parametrize("name", list(HOSTILE))
def test_hostile_weights_are_refused_fast_with_the_field_named(name):
    t0 = time.perf_counter()
    with pytest.raises(ExcitationFormatError) as exc:
        from_json(family(HOSTILE[name]), "spec")
    assert time.perf_counter() - t0 < 0.5
    assert "spec.terms[0].weight" in str(exc.value)


def test_the_grammar_prints_canonically_and_parses_back():
    for text in ["1/(k+1)^2", "2^-k", "(1/2)^(2*k+1)", "floor(k/2) + 1", "k*(3/4)", "-(1/2)", "(k^2)^(1/2)"]:
        e = grammar.parse(text)
        assert grammar.parse(grammar.unparse(e)) == e
    assert grammar.evaluate(grammar.parse("1.5e-3*k"), {"k": 2}) == Fraction(3, 1000)
    with pytest.raises(grammar.NotRational):
        grammar.evaluate(grammar.parse("sqrt(2)"), {})
    assert grammar.evaluate_arb(grammar.parse("sqrt(2)^2"), {}).contains(2)


def test_evaluation_is_bounded_by_bits_not_by_patience():
    e = grammar.parse("(1/3)^(1000*k)")
    t0 = time.perf_counter()
    with pytest.raises(grammar.GrammarError, match="bits"):
        grammar.evaluate(e, {"k": 10**4})
    assert time.perf_counter() - t0 < 0.5


@pytest.mark.parametrize(
    "spec, field",
    [
        ({"type": "family", "n": 1, "terms": [{"kind": "pulse", "at": "m^2 - 3*m + 5"}]}, "terms[0].at"),
        ({"type": "family", "n": 1, "terms": [{"kind": "pulse", "at": "m/2"}]}, "terms[0].at"),
        (family("k - 3"), "terms[0].weight"),
        (family("1", pattern={"fixed": [[1]], "cycle": [[1]]}), "terms[0].pattern"),
        (
            {
                "type": "family",
                "n": 2,
                "terms": [{"kind": "smooth", "weight": "1", "pattern": {"fixed": [[1, 2], [2, 1]]}}],
            },
            "pattern[0]",
        ),
        (
            {
                "type": "family",
                "n": 2,
                "terms": [
                    {
                        "kind": "smooth",
                        "weight": "1",
                        "pattern": {"rotation": {"R": [[1, 1], [0, 1]], "M": [[1, 0], [0, 0]]}},
                    }
                ],
            },
            "rotation.R",
        ),
        ({"type": "family", "n": 9, "terms": []}, "sequence.n"),
        ({"type": "prefix", "n": 1, "S": [[["-1"]]]}, "S[0]"),
        ({"type": "prefix", "n": 1, "S": [[["1/0"]]]}, "S[0]"),
        ({"type": "family", "n": 1, "terms": [{"kind": "smooth", "weight": "1", "colour": "red"}]}, "terms[0]"),
    ],
)
def test_bad_specs_name_the_field(spec, field):
    with pytest.raises(ExcitationFormatError) as exc:
        from_json(spec, "sequence")
    assert field in str(exc.value)


@pytest.fixture(scope="module")
def wpe_doc():
    return json.loads(json.dumps(generate(["WPE"], ["PE"], n=2, seed=2, params={"family": "decay"}).document))


@pytest.fixture(scope="module")
def gpe2_doc():
    return json.loads(json.dumps(generate(["GPE-2"], ["WPE"], n=1, seed=0).document))


def _edit(doc, cls, fn):
    d = copy.deepcopy(doc)
    fn(d["certificates"][cls]["data"])
    return d


def failing(doc):
    rep = check_document(doc, "f")
    assert rep.exit_code == 1, rep.text()
    return {e.cls: e.reason for e in rep.failures}


def test_an_inflated_wpe_lower_bound_is_rejected(wpe_doc):
    def inflate(data):
        data["lower"][0]["c"] = str(Fraction(data["lower"][0]["c"]) * 1000)

    assert "not proved below" in failing(_edit(wpe_doc, "WPE", inflate))["WPE"]


def test_an_inflated_mu_is_rejected(wpe_doc):
    def inflate(data):
        data["mu"] = str(Fraction(data["mu"]) * 10)

    assert "do not reach mu I" in failing(_edit(wpe_doc, "WPE", inflate))["WPE"]


def test_a_too_small_sum_bound_is_rejected(gpe2_doc):
    def shrink(data):
        data["bound"] = str(Fraction(data["bound"]) / 10)

    assert "below the proved bound" in failing(_edit(gpe2_doc, "7.15", shrink))["7.15"]


def test_a_misstated_closed_form_is_rejected(wpe_doc, gpe2_doc):
    d = copy.deepcopy(wpe_doc)
    d["certificates"]["WPE"]["data"]["bip"]["start"] = "m^2"
    assert "the stated start" in failing(d)["WPE"]
    d = copy.deepcopy(gpe2_doc)
    d["certificates"]["GPE-2"]["data"]["divergence"] = "obvious"
    assert "the stated divergence" in failing(d)["GPE-2"]


def test_a_misstated_trust_is_rejected(gpe2_doc):
    d = copy.deepcopy(gpe2_doc)
    d["certificates"]["7.15"]["trust"] = ["symbolic"]
    assert "states trust" in failing(d)["7.15"]


def test_a_wrong_pe_window_is_rejected(gpe2_doc):
    d = copy.deepcopy(gpe2_doc)
    pe = d["certificates"]["PE"]
    pe.update({"method": "vanishing-direction", "data": {"x": ["1"], "samples": [[0, "1", 0]]}, "trust": []})
    assert "is not below alpha" in failing(d)["PE"]


def test_a_prefix_gives_evidence_never_a_class(tmp_path):
    pre = Family.scalar("1/(k+1)").prefix(40)
    doc = document(Prefix(1, pre.mats), {}, has=["WPE"], lacks=[], extra={"evidence": evidence(Prefix(1, pre.mats))})
    rep = check_document(json.loads(json.dumps(doc)), "prefix")
    assert rep.exit_code == 1
    (bad,) = rep.failures
    assert bad.cls == "WPE" and "evidence on a prefix of 40 terms is not a proof" in bad.reason
    assert all(e.ok and "not a proof" in e.reason for e in rep.entries if e.side == "evid.")
    # without claims the same file passes: its evidence is verified
    doc["has"] = []
    assert check_document(json.loads(json.dumps(doc)), "prefix").exit_code == 0
    # a falsified evidence bound is caught
    doc["evidence"][-1]["data"]["eps"] = "100"
    assert check_document(json.loads(json.dumps(doc)), "prefix").exit_code == 1


def test_decide_classifies_a_users_spec_file(tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(family("3/(2*k+4) + (1/2)^k")))
    out = tmp_path / "cert.json"
    assert ltf(["excitation", "decide", str(spec), "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["has"] == ["WPE", "MEOP", "OP", "7.15", "GPE-2", "GPE-1"] and doc["lacks"] == ["PE"]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(family("2^(2^k)")))
    capsys.readouterr()
    assert ltf(["excitation", "decide", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "bad.json: sequence.terms[0].weight" in err and "affine" in err


def test_a_malformed_certificate_is_exit_2_naming_the_field(tmp_path, capsys, gpe2_doc):
    d = copy.deepcopy(gpe2_doc)
    del d["certificates"]["GPE-2"]["data"]["mu"]
    p = write_document(tmp_path / "m.json", d)
    capsys.readouterr()
    assert ltf(["excitation", "check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "m.json" in err and "data.mu" in err
    d = copy.deepcopy(gpe2_doc)
    d["has"].append("XPE")
    p = write_document(tmp_path / "u.json", d)
    assert ltf(["excitation", "check", str(p)]) == 2
    assert "unknown class 'XPE'" in capsys.readouterr().err


def test_decisions_on_rational_function_weights_use_sturm_bounds():
    d = decide(from_json(family("(k+2)/((k+1)*(k+3))")))  # ~ 1/k: WPE, not PE
    assert d.has == ["WPE", "MEOP", "OP", "7.15", "GPE-2", "GPE-1"] and d.lacks == ["PE"]
    d = decide(from_json(family("1/(k^2+1)")))  # ~ 1/k^2: GPE-2, not (7.15)
    assert d.has == ["GPE-2", "GPE-1"] and "7.15" in d.lacks
