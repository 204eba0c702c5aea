"""The constructions of the chapter's proofs turn certificates into certificates, which the checker
accepts: Theorem 12 (WPE => MEOP), Corollary 4 (a constant lower bound), Proposition 7 (PE <=> a
MEOP of constant-length windows), Theorem 11's windows (7.16) on prefixes."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from oracles.excitation import Kernel, check_document, constructions, decide, document, generate
from oracles.excitation.certificates import write_document
from oracles.excitation.prefix_evidence import evidence, verify_records
from oracles.excitation.sequences import Family, Pattern, Prefix
from theorems.app.cli import main as ltf


def checks(family, certs):
    doc = json.loads(json.dumps(document(family, certs)))
    rep = check_document(doc, "constructed")
    assert rep.exit_code == 0, rep.text()
    return rep


@pytest.mark.parametrize(
    "family",
    [
        Family.scalar("1/(k+1)"),
        Family.scalar("(k+1)^(-1/2) + (1/2)^k"),
        Family.pulses("m*(m+3)/2", "(m+1)^(-1/2)"),
        Family.pulses("m*(m+3)/2"),
    ],
    ids=["harmonic", "sqrt-plus-geometric", "decaying-pulses", "pulses"],
)
def test_theorem12_and_corollary4_give_a_constant_lower_bound(family):
    d = decide(family)
    wpe = d.certificates["WPE"]
    meop = constructions.theorem12(wpe)
    const = constructions.corollary4(wpe)
    k = Kernel(family)
    assert k.verify(meop).ok and k.verify(const).ok
    assert Fraction(meop.data["inf"]) > 0
    checks(family, dict(d.certificates, MEOP=meop, WPE=const))


def test_the_oresme_grouping_is_theorem12_on_the_harmonic_series():
    wpe = decide(Family.scalar("1/(k+1)")).certificates["WPE"]
    meop = constructions.theorem12(wpe)
    assert meop.data["bip"] == {"kind": "dyadic", "of": {"kind": "uniform", "length": 1}}
    assert meop.data["inf"] == "1/2"  # 1 + 1/2 + (1/3 + 1/4) + (1/5 + ... + 1/8) + ...


def test_proposition7_both_ways_on_a_pe_sequence():
    g = generate(["PE"], [], n=2, seed=4, params={"family": "periodic"})
    fam = g.family
    pe = g.decision.certificates["PE"]
    meop = constructions.pe_to_meop(pe)
    wpe = constructions.pe_to_meop(pe, cls="WPE")  # "every PE sequence is WPE"
    uniform = decide(fam).certificates["MEOP"]
    assert uniform.data["bip"]["kind"] == "uniform"
    back = constructions.meop_to_pe(uniform)
    assert back.data["N"] == 2 * uniform.data["bip"]["length"] - 1
    checks(fam, dict(g.decision.certificates, MEOP=meop, WPE=wpe, PE=back))


def test_a_variable_bip_gives_no_pe_certificate():
    """Corollary 5: the non-PE GAS sequences have MEOPs only with variable BIPs."""
    meop = decide(Family.scalar("1/(k+1)")).certificates["MEOP"]
    with pytest.raises(ValueError, match="constant-length"):
        constructions.meop_to_pe(meop)


def test_wpe_gives_gpe2_and_715_by_construction():
    fam = Family.pulses("2*m*(m+1)/2 + m", "1/(m+1)")
    wpe = decide(fam).certificates["WPE"]
    k = Kernel(fam)
    assert k.verify(constructions.gpe2_from_wpe(wpe)).ok and k.verify(constructions.c715_from_wpe(wpe)).ok


def test_theorem11_windows_reach_eps_on_a_prefix():
    pre = Family.scalar("1/(k+1)").prefix(200)
    eps = Fraction(1, 2)
    wins = constructions.theorem11_windows(pre, eps)
    assert wins[0] == (0, 0) and all(b >= a for a, b in wins)
    assert all(lo >= eps for lo in constructions.window_bounds(pre, wins))
    # n = 2: lambda_max of the union enters (7.16), windows are longer than the greedy ones
    two = Family.pulses("m*(m+3)/2", pattern=Pattern.vectors_([[1, 0], [1, 1]]))
    pre2 = two.prefix(300)
    t11 = constructions.theorem11_windows(pre2, Fraction(1, 4))
    greedy = constructions.greedy_windows(pre2, Fraction(1, 4))
    assert all(lo >= Fraction(1, 4) for lo in constructions.window_bounds(pre2, t11))
    assert len(t11) < len(greedy)


def test_theorem12_grouping_printed_and_corrected():
    lams = [Fraction(1), Fraction(1, 2), Fraction(1, 2), Fraction(1, 3), Fraction(1, 3), Fraction(1, 3)]
    groups, thr = constructions.theorem12_groups(lams, printed=True)
    assert thr == 1 and groups == [(0, 0), (1, 2), (3, 5)]  # each later group has >= 2 windows (n > p)
    groups, thr = constructions.theorem12_groups([Fraction(0)] + lams, printed=False)
    assert thr == 1 and groups[0] == (0, 1)


def test_constructions_from_the_command_line(tmp_path):
    f = tmp_path / "harmonic.json"
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(Family.scalar("1/(k+1)").to_json()))
    assert ltf(["excitation", "decide", str(spec), "--out", str(f)]) == 0
    for c in ("theorem12", "corollary4"):
        out = tmp_path / f"{c}.json"
        assert ltf(["excitation", "construct", c, str(f), "--out", str(out)]) == 0
        assert ltf(["excitation", "check", str(out)]) == 0
    # on a prefix: the windows of Theorem 11, verified as evidence
    pre = Family.pulses("m*(m+3)/2").prefix(60)
    pf = write_document(tmp_path / "prefix.json", document(Prefix(1, pre.mats), {}, has=[], lacks=[]))
    out = tmp_path / "t11.json"
    assert ltf(["excitation", "construct", "theorem11", str(pf), "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    kinds = {r["kind"] for r in doc["evidence"]}
    assert {"theorem11-windows", "greedy-windows"} <= kinds
    assert all(e.ok for e in verify_records(Prefix(1, pre.mats), doc["evidence"], "ev"))
    assert evidence(Prefix(1, pre.mats))[0]["class"] == "PE"
