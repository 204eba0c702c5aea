"""The NIST StRD tier: parsing by grammar, the prior's bias bound, LRE, and the reference's accuracy."""

from __future__ import annotations

import argparse
import json
from fractions import Fraction as F

import pytest

from oracles import strd
from oracles.numerics import reference as R

SETS = {s.name: s for s in strd.load_all()}


def test_all_eleven_datasets_parse_with_their_declared_counts():
    assert sorted(SETS) == sorted(
        [
            "Norris",
            "Pontius",
            "NoInt1",
            "NoInt2",
            "Filip",
            "Longley",
            "Wampler1",
            "Wampler2",
            "Wampler3",
            "Wampler4",
            "Wampler5",
        ]
    )
    counts = {name: (s.n, s.observations) for name, s in SETS.items()}
    assert counts["Norris"] == (2, 36) and counts["Filip"] == (11, 82) and counts["Longley"] == (7, 16)
    assert counts["NoInt2"] == (1, 3) and all(counts[f"Wampler{i}"] == (6, 21) for i in range(1, 6))
    assert all(s.digits == 15 for s in SETS.values())


def test_model_lines_are_read_by_the_grammar():
    filip = SETS["Filip"]  # "B0 + B1*x + B2*(x**2) + ... + B9*(x**9) + B10*(x**10)"
    assert [(t.param, t.var, t.power) for t in filip.terms] == [("B0", None, 0), ("B1", "x", 1)] + [
        (f"B{j}", "x", j) for j in range(2, 11)
    ]
    assert [t.var for t in SETS["Longley"].terms] == [None, "x1", "x2", "x3", "x4", "x5", "x6"]
    assert [(t.var, t.power) for t in SETS["NoInt1"].terms] == [("x", 1)]  # no intercept
    assert SETS["Norris"].certified["B0"] == F("-0.262323073774029")
    assert SETS["Wampler2"].certified["B5"] == F(1, 10**5)
    assert SETS["Pontius"].certified["B2"] == F("-0.316081871345029E-14")


def corrupt(tmp_path, name, old, new):
    text = SETS[name].path.read_bytes().decode("ascii")
    assert old in text
    p = tmp_path / f"{name}.dat"
    p.write_bytes(text.replace(old, new, 1).encode("ascii"))
    return p


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("B1*x + e", "B1*exp(x) + e", "unrecognised model term"),
        ("338.8      337.4", "__import__('os')  337.4", "expected 2 numbers"),
        ("36 Observations", "37 Observations", "observations"),
        ("B1         1.00211681802045", "B7         1.00211681802045", "do not match"),
        ("2 Parameters (B0,B1)", "3 Parameters (B0,B1)", "declares 3 parameters"),
    ],
)
def test_files_that_break_the_grammar_are_refused_with_file_and_line(tmp_path, old, new, message):
    with pytest.raises(strd.StrdFormatError, match=message) as info:
        strd.parse(corrupt(tmp_path, "Norris", old, new))
    assert "Norris.dat" in str(info.value)


def test_lre_is_nists_definition():
    c = F("1.00211681802045")
    assert strd.lre(c, c) == 15.0
    assert abs(strd.lre(F(1) + F(1, 10**7), F(1)) - 7.0) < 1e-12
    assert strd.lre(F(1, 10**9), F(0)) == 9.0  # absolute error for a zero certified value
    assert strd.lre(F(5), F(1)) == 0.0  # floored
    assert strd.lre(1.0, F(1)) == 15.0 and strd.lre(0.1, F(1, 10)) > 15.0 - 1e-9  # capped


def test_the_prior_bias_bound_holds_against_the_exact_bias():
    ds = SETS["Norris"]
    m, bound, theta_ols = strd.prior_scale(ds)
    assert bound <= 1e-20 and strd.prior_scale(ds, target=F(1, 10**10))[0] < m
    n = ds.n
    P0 = [[10**m if i == j else 0 for j in range(n)] for i in range(n)]
    traj = R.run(R.RLS([0] * n, P0, backend="exact"), ds.design(), ds.y(), record_P=False)
    theta = [traj.backend.to_fraction(x) for x in traj.theta[-1]]
    bias = max(abs(a - b) for a, b in zip(theta, theta_ols)) / min(abs(b) for b in theta_ols)
    assert 0 < bias <= F(bound)


def test_reference_rls_reaches_lre_14_on_every_dataset():
    for name, ds in SETS.items():
        f = strd.fit(ds)
        assert min(f.lre_reference) >= strd.TARGET_LRE, name
        assert f.rel_radius <= 1e-20 and f.bias_bound <= 1e-20
        # the reference is as accurate as the exact least-squares solution: NIST's 15-digit rounding is the limit
        assert min(f.lre_reference) >= min(f.lre_exact_ols) - 1e-6, name


def test_exact_backend_agrees_with_the_certified_arb_run():
    ds = SETS["Longley"]
    a, e = strd.fit(ds), strd.fit(ds, backend="exact")
    assert e.prec is None and e.rel_radius == 0.0
    assert all(abs(x - y) < 1e-9 for x, y in zip(a.lre_reference, e.lre_reference))


def test_ltf_strd_json_and_the_failure_threshold(capsys):
    parser = argparse.ArgumentParser()
    strd.add_arguments(parser)
    assert strd.main(parser.parse_args(["--format", "json", "--dataset", "NoInt2", "--dataset", "Norris"])) == 0
    out = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in out["datasets"]] == ["Norris", "NoInt2"]
    assert all(d["min_lre_reference"] >= 14 for d in out["datasets"])
    assert strd.main(parser.parse_args(["--dataset", "Norris", "--fail-below", "16"])) == 1
    table = capsys.readouterr().out
    assert "Norris" in table and "LRE" in table
    assert strd.main(parser.parse_args(["--dataset", "nothing"])) == 2
