"""Locating a claim's passage in the thesis text: sections by heading, equations by tag, labels, quotes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from theorems.app.site.thesis import ThesisText, thesis_path

TEXT = """\
# TABLE OF CONTENTS
3.5 Modified RLS . . . . .	28
3.6 Approximation of RLS by MRLS . . . . .	34

## CHAPTER 3

# A Modified Recursive Least Squares Algorithm

### 3.5 Modified RLS

Consider the update

$$P_{k+1} = \\gamma P_k + \\beta I. \\quad (3.17)$$

where  $\\gamma > 1$ .

**Theorem 3.1.** Let  $\\alpha \\in (0, 1)$ . Then

$$0 < \\sigma(\\alpha) < \\sigma(0). \\quad (3.15)$$

**Proof.** It follows from (3.17) that the bound holds.

#### 3.5.1 A subsection

$$x = 1.\\tag{3.18}$$

## 3.6 Approximation of RLS by MRLS

In this section, by (3.17), MRLS approximates RLS as a limiting case when beta tends to zero.

### 3.10 Example 3: Sudden Loss of Persistency with Sensor

#### Noise

The RLS covariance diverges when the driving signal loses persistency at k = 5000.

## Conclusions and Future Research

Unnumbered text.

## CHAPTER 4

### 4.1 Preface
"""


@pytest.fixture(scope="module")
def text() -> ThesisText:
    return ThesisText(TEXT, "synthetic")


def line_of(needle: str) -> int:
    return next(i for i, line in enumerate(TEXT.splitlines(), 1) if needle in line)


def test_sections_run_from_their_heading_to_the_next_that_is_not_a_subsection(text):
    s = text.sections["3.5"]
    assert s.start == line_of("### 3.5 Modified RLS") and s.title == "Modified RLS"
    assert s.end == line_of("## 3.6") - 1  # the subsection 3.5.1 belongs to it
    assert text.sections["3.5.1"].end == s.end
    assert text.sections["3.6"].end == line_of("### 3.10") - 1
    # "#### Noise" right below its heading continues it; an unnumbered heading of the same level ends it
    assert text.sections["3.10"].end == line_of("## Conclusions") - 1
    assert text.sections["4.1"].start == line_of("### 4.1")
    # the table of contents is not a heading
    assert text.sections["3.6"].start == line_of("## 3.6")


def test_equations_are_found_by_their_tags(text):
    assert text.equations == {"3.17": line_of("(3.17)$$"), "3.15": line_of("(3.15)$$"), "3.18": line_of("tag{3.18}")}


def test_a_claim_is_located_by_its_equation_tags_with_the_sentence_around(text):
    p = text.locate("3.5", ["(3.15)"], "Theorem 3.1 (MRLS)")
    assert p.found and p.section.number == "3.5"
    (x,) = p.excerpts
    assert x.start == line_of("**Theorem 3.1.**") and x.end == line_of("(3.15)$$")
    assert "(3.15)" in x.why and "label" in x.why
    assert p.line_range == (x.start, x.end)


def test_equations_displayed_in_another_section_are_listed_with_their_line(text):
    p = text.locate("3.6", ["(3.17)", "(3.99)"], "Section 3.6")
    assert p.elsewhere == (("3.17", line_of("(3.17)$$"), "3.5"),)
    assert p.missing == ("3.99",)
    (x,) = p.excerpts  # the text of 3.6 that cites (3.17)
    assert x.start == line_of("In this section, by (3.17)") and "cites (3.17)" in x.why
    assert "refers to the claim's equations" in p.note


def test_a_proof_label_finds_the_proof(text):
    p = text.locate("3.5", [], "Theorem 3.1 (proof)")
    (x,) = p.excerpts
    assert x.start == line_of("**Proof.**") and "proof of Theorem 3.1" in x.why


def test_a_quoted_behaviour_is_found_by_its_words(text):
    p = text.locate(
        "3.10", [], "Example 3", "When the driving signal loses persistency at k = 5000, the RLS covariance"
    )
    (x,) = p.excerpts
    assert x.start == line_of("The RLS covariance diverges") and "statement's words" in p.note


def test_what_is_not_found_is_said_never_guessed(text):
    p = text.locate("5.9", ["(5.1)"], "Lemma 9")
    assert not p.found and not p.excerpts and "5.9" in p.note and "not a numbered heading" in p.note
    p = text.locate("3.6", [], "Section 3.6")
    assert p.found and "heading only" in p.note and p.excerpts[0].start == line_of("## 3.6")
    p = text.locate("3.5.7", ["(3.15)"], "")
    assert "3.5.7 has no heading" in p.note and p.section.number == "3.5"


@pytest.mark.skipif(not thesis_path().is_file(), reason="the thesis text is not at ../shared (set LTF_SHARED)")
def test_every_claim_of_the_saved_report_is_located_in_the_thesis():
    t = ThesisText.from_file(thesis_path())
    assert t.sections["3.5"].title == "Modified RLS" and t.lines[t.equations["3.15"] - 1].endswith("(3.15)$$")
    assert t.section_at(t.equations["3.15"]).number == "3.5"
    assert t.sections["7.2"].title == "Introduction"
    report = json.loads((Path(__file__).parent / "fixtures" / "report-ch3-quick.json").read_text())
    for c in report["claims"]:
        r = c["ref"]
        p = t.locate(r["section"], r["equations"], r["label"], c["statement"])
        assert p.found and p.section is not None and p.section.number == r["section"], c["id"]
        assert "heading only" not in p.note, (c["id"], p.note)
        lo, hi = p.line_range
        assert p.section.start <= lo <= hi <= p.section.end
        for e in r["equations"]:
            key = e.strip("()")
            assert key in t.equations, (c["id"], e)
            assert any(x.start <= t.equations[key] <= x.end for x in p.excerpts) or key in {q[0] for q in p.elsewhere}
