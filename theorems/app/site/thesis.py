"""Locate a claim's passage in the thesis text by its section, equation tags and label.

The thesis text (``../shared/thesis/``, found by :func:`oracles.shared.shared_path`) is Markdown
with LaTeX: sections are headings such as ``### 3.5 Modified RLS`` or ``## 7.2 Introduction`` (the
level varies; ``## CHAPTER 4`` starts a chapter), displayed equations are one line each, tagged
``\\quad (3.15)$$`` or ``\\tag{3.45}``, and results start with ``**Theorem 4.**``.

:meth:`ThesisText.locate` finds, for a claim's section, equations and label:

* the section's lines (a section runs from its heading to the next heading that is not one of its
  subsections, a chapter heading, or an unnumbered heading of the same or a higher level);
* excerpts around the equation tags that lie in the section (tags close together form one excerpt,
  with the sentence that introduces the first display and the "where ..." line after the last),
  and the paragraph of the claim's label (``**Theorem 4.**``) when it lies elsewhere in the section;
* without such tags, the label's paragraph (``**Theorem 4.**``, ``**Proof of Theorem 3.**``,
  ``Figure 4.1:``) in the section; without that, the lines of the section that cite the claim's
  equations ("... by (3.12)"); without those, the section's heading, said to be all that was found;
* beside these, the line that quotes the statement (six consecutive words in common: the
  behaviours of the examples are quoted from the text);
* equations displayed outside the section (a claim of section 3.6 about (3.17)), each with its line
  and section, and equations that are not tagged anywhere.

Nothing is guessed: a passage that is not found says what was looked for (:attr:`Passage.note`).
Line numbers are 1-based, as editors and ``sed -n A,Bp`` count them.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = ["ThesisText", "Section", "Excerpt", "Passage", "thesis_path", "MAX_BYTES"]

#: Largest thesis text read (the thesis is 260 kB).
MAX_BYTES = 16 * 1024 * 1024
#: Most lines of a section searched for one claim (the longest section of the thesis has 141), so
#: that locating every claim of a report costs at most this many lines per claim.
MAX_SCAN = 4000

_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*$")
_NUMBERED = re.compile(r"^(?:\*\*)?\s*(\d+(?:\.\d+)+)\.?\s+(.*?)(?:\*\*)?$")
_CHAPTER = re.compile(r"^(?:\*\*)?CHAPTER\s+(\d+)(?:\*\*)?$", re.I)
_TAG = re.compile(r"(?:\\quad|\\qquad)\s*\((\d+\.\d+)\)|\\tag\*?\{\(?(\d+\.\d+)\)?\}")
_EQ = re.compile(r"\d+\.\d+")
_LABEL = re.compile(r"\b(Theorem|Lemma|Proposition|Corollary|Definition|Example|Remark|Figure)\s+(\d+(?:\.\d+)?)")

_CLUSTER = 8  # tags at most this many lines apart share an excerpt
_BEFORE = 6  # lines searched above a display for the sentence that introduces it
_AFTER = 3  # lines searched below the last display for its "where ..." continuation
_LABEL_LINES = 12  # lines of a result's paragraph shown from its label
_QUOTE_WORDS = 6  # consecutive words of the statement that identify a quoted sentence
_WORD = re.compile(r"[a-z0-9]+")


def thesis_path() -> Path:
    """Where the thesis text is expected (``oracles.shared.shared_path``; ``$LTF_SHARED`` overrides)."""
    from oracles.shared import THESIS, shared_path

    return shared_path(*THESIS)


@dataclass(frozen=True)
class Section:
    """A numbered section: ``number`` ("3.5"), its title and its lines ``start..end`` (1-based, inclusive)."""

    number: str
    title: str
    start: int
    end: int
    level: int

    def contains(self, line: int) -> bool:
        return self.start <= line <= self.end


@dataclass(frozen=True)
class Excerpt:
    """Lines ``start..end`` of the text and why they were chosen."""

    start: int
    end: int
    lines: tuple[str, ...]
    why: str


@dataclass(frozen=True)
class Passage:
    """Where a claim comes from in the thesis text (see the module docstring)."""

    found: bool
    section: Section | None
    excerpts: tuple[Excerpt, ...]
    #: (equation, line, number of the section it is displayed in, or "")
    elsewhere: tuple[tuple[str, int, str], ...]
    #: equations of the claim tagged nowhere in the text
    missing: tuple[str, ...]
    note: str

    @property
    def line_range(self) -> tuple[int, int] | None:
        """First and last line of the excerpts in the claim's section (``None`` if there are none)."""
        if not self.excerpts:
            return None
        return min(e.start for e in self.excerpts), max(e.end for e in self.excerpts)


def _equations(equations: Iterable[str]) -> list[str]:
    out: list[str] = []
    for e in equations:
        for m in _EQ.findall(e):
            if m not in out:
                out.append(m)
    return out


class ThesisText:
    """The thesis text with its numbered sections and equation tags indexed."""

    def __init__(self, text: str, path: str = "") -> None:
        self.path = path
        self.lines: tuple[str, ...] = tuple(text.splitlines())
        self.sections: dict[str, Section] = {}
        self.equations: dict[str, int] = {}
        self._index()
        self._tags_at: dict[int, list[str]] = {}  # line -> the equations tagged on it, in order
        for e, ln in sorted(self.equations.items(), key=lambda x: x[1]):
            self._tags_at.setdefault(ln, []).append(e)
        self._section_at: dict[int, Section | None] = {}

    @classmethod
    def from_file(cls, path: str | Path) -> ThesisText:
        """Read the text: a regular file (a FIFO or a device is refused, never waited on) of at most
        :data:`MAX_BYTES`; raises ``ValueError`` (:class:`oracles.files.CaseFormatError`) with the path."""
        from oracles.files import read_bytes

        raw = read_bytes(path, MAX_BYTES)
        return cls(raw.decode("utf-8", errors="replace"), str(path))

    # ---- index ---------------------------------------------------------------------------------
    def _index(self) -> None:
        heads: list[tuple[int, int, str, str]] = []  # (line, level, kind, number-or-title)
        for i, line in enumerate(self.lines, 1):
            for m in _TAG.finditer(line):
                self.equations.setdefault(m.group(1) or m.group(2), i)
            h = _HEADING.match(line)
            if not h:
                continue
            level, body = len(h.group(1)), h.group(2)
            if _CHAPTER.match(body):
                heads.append((i, level, "chapter", _CHAPTER.match(body).group(1)))
            elif n := _NUMBERED.match(body):
                heads.append((i, level, "section", n.group(1) + "\0" + n.group(2).strip("* ")))
            else:
                heads.append((i, level, "other", body))
        last = len(self.lines)
        for k, (line, level, kind, value) in enumerate(heads):
            if kind != "section":
                continue
            number, title = value.split("\0", 1)
            end = last
            for line2, level2, kind2, value2 in heads[k + 1 :]:
                if kind2 == "chapter":
                    end = line2 - 1
                    break
                if kind2 == "section":
                    if not value2.split("\0", 1)[0].startswith(number + "."):
                        end = line2 - 1
                        break
                elif level2 <= level and line2 - line > 2:  # "#### Noise" right below a heading continues it
                    end = line2 - 1
                    break
            self.sections.setdefault(number, Section(number, title, line, end, level))

    def section_at(self, line: int) -> Section | None:
        """The innermost numbered section holding ``line``."""
        if line not in self._section_at:
            best = None
            for s in self.sections.values():
                if s.contains(line) and (best is None or s.start >= best.start):
                    best = s
            self._section_at[line] = best
        return self._section_at[line]

    def _excerpt(self, start: int, end: int, why: str) -> Excerpt:
        return Excerpt(start, end, self.lines[start - 1 : end], why)

    # ---- locate --------------------------------------------------------------------------------
    def locate(self, section: str, equations: Sequence[str] = (), label: str = "", statement: str = "") -> Passage:
        """The passage of a claim printed in ``section`` with ``equations``, ``label`` and ``statement``."""
        eqs = _equations(equations)
        missing = tuple(e for e in eqs if e not in self.equations)
        sec = self.sections.get(section)
        note = ""
        if sec is None and "." in section:
            parent = section.rsplit(".", 1)[0]
            if parent in self.sections and parent.count(".") >= 1:
                sec = self.sections[parent]
                note = f"section {section} has no heading in the text; its parent section {parent} is used. "
        inside = [e for e in eqs if e in self.equations and sec is not None and sec.contains(self.equations[e])]
        elsewhere = tuple(
            (e, self.equations[e], getattr(self.section_at(self.equations[e]), "number", ""))
            for e in eqs
            if e in self.equations and e not in inside
        )
        if sec is None:
            what = f"section {section!r} is not a numbered heading of the text"
            if elsewhere:
                excerpts = tuple(self._excerpt(ln, ln, f"({e}) displayed here") for e, ln, _ in elsewhere)
                return Passage(
                    True, None, excerpts, (), missing, f"{what}; the claim's equations were found by their tags"
                )
            return Passage(
                False, None, (), (), missing, what + (f"; equations {', '.join(eqs)} are not tagged" if eqs else "")
            )
        lab = self._label(label, sec)
        quote = self._quote(statement, sec)
        if inside:
            excerpts = list(self._around(sorted(self.equations[e] for e in inside), sec))
            how = f"located by the equation tags {', '.join('(' + e + ')' for e in inside)}"
            for extra, what in ((lab, "the label"), (quote, "the statement's words")):
                if extra is not None:
                    excerpts = self._merge([*excerpts, extra])
                    how += f" and {what}"
            return Passage(True, sec, tuple(excerpts), elsewhere, missing, note + f"{how} in section {sec.number}")
        if lab is not None or quote is not None:
            found = [x for x in (lab, quote) if x is not None]
            how = " and ".join(w for x, w in ((lab, "the label"), (quote, "the statement's words")) if x is not None)
            return Passage(True, sec, tuple(self._merge(found)), elsewhere, missing,
                           note + f"located by {how} in section {sec.number}")  # fmt: skip
        refs = self._references(eqs, sec)
        if refs:
            return Passage(True, sec, refs, elsewhere, missing,
                           note + f"located by the text of section {sec.number} that refers to the claim's equations "
                           "(they are displayed in other sections)")  # fmt: skip
        head = self._excerpt(sec.start, min(sec.end, sec.start + 2), f"heading of section {sec.number}")
        why = "no equation tag of the claim" + (" and no label" if label else "") + " was found in it"
        return Passage(
            True, sec, (head,), elsewhere, missing, note + f"section {sec.number} located by its heading only: {why}"
        )

    def _around(self, anchors: list[int], sec: Section) -> tuple[Excerpt, ...]:
        clusters: list[list[int]] = [[anchors[0]]]
        for a in anchors[1:]:
            if a - clusters[-1][-1] <= _CLUSTER:
                clusters[-1].append(a)
            else:
                clusters.append([a])
        out = []
        for cl in clusters:
            a, b = cl[0], cl[-1]
            start = a
            for ln in range(a - 1, max(sec.start, a - _BEFORE) - 1, -1):
                text = self.lines[ln - 1].strip()
                if text and not text.startswith("$$"):
                    start = ln
                    break
            end = b
            for ln in range(b + 1, min(sec.end, b + _AFTER) + 1):
                text = self.lines[ln - 1].strip()
                if not text:
                    continue
                if text.startswith(("where", "for ", "and ", "with ")) or text[:1].islower():
                    end = ln
                break
            tags = ", ".join(f"({e})" for ln in sorted(set(cl)) for e in self._tags_at.get(ln, ()))
            out.append(self._excerpt(start, end, f"equation tag{'s' if len(cl) > 1 else ''} {tags}"))
        return tuple(out)

    def _merge(self, excerpts: Iterable[Excerpt]) -> list[Excerpt]:
        """Overlapping or adjacent excerpts joined (their reasons listed together)."""
        out: list[Excerpt] = []
        for x in sorted(excerpts, key=lambda x: (x.start, x.end)):
            if out and x.start <= out[-1].end + 1:
                last = out.pop()
                x = self._excerpt(last.start, max(last.end, x.end), f"{last.why}; {x.why}")
            out.append(x)
        return out

    def _quote(self, statement: str, sec: Section) -> Excerpt | None:
        """The line of the section sharing the most runs of :data:`_QUOTE_WORDS` consecutive words with
        the statement (a behaviour quoted from the text: "RLS and MRLS quickly converge ...")."""
        words = _WORD.findall(statement.lower())
        n = _QUOTE_WORDS
        grams = {tuple(words[i : i + n]) for i in range(len(words) - n + 1)}
        if not grams:
            return None
        best, hits = 0, 0
        for ln in range(sec.start, min(sec.end, sec.start + MAX_SCAN) + 1):
            w = _WORD.findall(self.lines[ln - 1].lower())
            k = sum(tuple(w[i : i + n]) in grams for i in range(len(w) - n + 1))
            if k > hits:
                best, hits = ln, k
        if not hits:
            return None
        return self._excerpt(best, best, "the statement's words")

    def _references(self, eqs: Sequence[str], sec: Section) -> tuple[Excerpt, ...]:
        """Lines of the section whose text cites one of ``eqs`` as "(3.12)"."""
        out = []
        for ln in range(sec.start, min(sec.end, sec.start + MAX_SCAN) + 1):
            cited = [e for e in eqs if f"({e})" in self.lines[ln - 1]]
            if cited:
                out.append(self._excerpt(ln, ln, "cites " + ", ".join(f"({e})" for e in cited)))
        return tuple(out)

    def _label(self, label: str, sec: Section) -> Excerpt | None:
        proof = "proof" in label.lower()
        if proof:
            found = self._proof(label, sec)
            if found is not None:
                return found
        for word, num in _LABEL.findall(label):
            pats = [rf"^\*\*Proof of {word} {re.escape(num)}\.?\*\*"] if proof else []
            pats += [rf"^\*\*{word} {re.escape(num)}\.?\*\*", rf"^{word} {re.escape(num)}:"]
            for pat in pats:
                rx = re.compile(pat)
                for ln in range(sec.start, min(sec.end, sec.start + MAX_SCAN) + 1):
                    if rx.match(self.lines[ln - 1].strip()):
                        end = ln
                        for ln2 in range(ln + 1, min(sec.end, ln + _LABEL_LINES) + 1):
                            if word == "Figure":  # a caption is one line
                                break
                            t = self.lines[ln2 - 1].strip()
                            if t and not (t.startswith("$$") or t[:1].islower()):
                                break  # the next paragraph: the result's statement ends with its displays
                            if t:
                                end = ln2
                        return self._excerpt(ln, end, f"label {word} {num}" + (" (proof)" if "Proof" in pat else ""))
        return None

    def _proof(self, label: str, sec: Section) -> Excerpt | None:
        """The first lines of the proof of the result a "(proof)" label names: ``**Proof of Theorem 3.**``,
        or the ``**Proof.**`` that follows the result's own paragraph."""
        for word, num in _LABEL.findall(label):
            n = re.escape(num)
            own = re.compile(rf"^\*\*Proof of {word} {n}\.?\*\*")
            result = re.compile(rf"^\*\*{word} {n}\.?\*\*")
            start = None
            for ln in range(sec.start, min(sec.end, sec.start + MAX_SCAN) + 1):
                t = self.lines[ln - 1].strip()
                if own.match(t):
                    start = ln
                    break
                if result.match(t):
                    for ln2 in range(ln + 1, min(sec.end, ln + _LABEL_LINES) + 1):
                        t2 = self.lines[ln2 - 1].strip()
                        if t2.startswith("**Proof"):
                            start = ln2
                            break
                        if t2.startswith("**"):
                            break
                    if start is not None:
                        break
            if start is None:
                continue
            end = start
            for ln in range(start + 1, min(sec.end, start + _LABEL_LINES) + 1):
                t = self.lines[ln - 1].strip()
                if t.startswith("**") or _HEADING.match(t):
                    break
                if t:
                    end = ln
            return self._excerpt(start, end, f"the proof of {word} {num} (its first lines)")
        return None
