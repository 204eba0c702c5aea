"""Regressions of individual claims' checks (the verdict of every claim is pinned by
``tests/test_verdicts.py``)."""

from __future__ import annotations


def test_lemma5_is_not_refuted_by_values_that_round_to_the_same_float():
    # a false alarm the deep budget once raised: limsup lambda_max(A_k) was taken with a float key,
    # so 0 and 2^-1500 tied and the maximum came out as 0 (an exact "margin" of -2^-1500)
    from fractions import Fraction

    from theorems.engine.numeric import decide
    from theorems.thesis.ch4.lemmas import R_L5

    eps = Fraction(1, 2**1500)
    inputs = {"As": [[[0]], [[0]], [[eps]]], "Bs": [[[0]], [[0]], [[1]]]}
    d = decide(R_L5, inputs)
    assert d.status == "holds" and d.margin == "0"  # exact: the bound is attained
