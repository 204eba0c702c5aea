"""A pytest plugin that runs :func:`oracles.check` on your implementation as test items.

Registered through the ``pytest11`` entry point of the distribution, so it is active wherever
``learning-to-forget`` is installed and does nothing unless ``--ltf-factory`` is given::

    pytest --ltf-factory mypkg.rls:make --ltf-algorithm crf --ltf-n 1-3 --ltf-p 1 --ltf-P0 scaled-identity

The campaign runs once, at collection (it is deterministic: the same seed gives the same
items), and yields one item per group of failing or weak cases (``ltf[crf]::fails:<cause>:<regime>``,
``ltf[crf]::weak:<formulation>:<regime>``) and one item for the whole campaign.  A failing group's
item fails with its minimal case (saved under ``--ltf-save`` for ``oracles.replay``); a weak
group's item passes and says which formulation loses digits where; the campaign item fails when
any case fails.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

__all__ = ["pytest_addoption", "pytest_collection_modifyitems", "LtfItem"]


def pytest_addoption(parser: pytest.Parser) -> None:
    g = parser.getgroup("ltf", "learning-to-forget conformance (oracles.check)")
    g.addoption("--ltf-factory", default=None, help="MODULE:FACTORY of the implementation to check")
    g.addoption("--ltf-algorithm", default="crf", help="rls, crf, vrf, efra, mrls, matrix or sgd (default crf)")
    g.addoption("--ltf-cases", type=int, default=100, help="generated cases (default 100)")
    g.addoption("--ltf-seed", type=int, default=0, help="seed of the campaign (default 0)")
    g.addoption("--ltf-n", default="1-4", help="profile: parameters N or LO-HI (default 1-4)")
    g.addoption("--ltf-p", default="1-3", help="profile: outputs N or LO-HI (default 1-3)")
    g.addoption("--ltf-P0", default="any", help="profile: any, scaled-identity or diagonal")
    g.addoption("--ltf-theta0", default="any", help="profile: any or zero")
    g.addoption("--ltf-precision", default=None, help="working precision (default: from the dtype)")
    g.addoption("--ltf-no-laws", action="store_true", help="no forgetting-law objects")
    g.addoption("--ltf-no-rules", action="store_true", help="no rule objects")
    g.addoption("--ltf-strict", action="store_true", help="no weaker formulation accepted")
    g.addoption("--ltf-save", default=None, help="directory for the minimal cases of the groups")


class LtfItem(pytest.Item):
    """One group of the campaign (or the campaign itself)."""

    def __init__(self, *, report: Any, group: Any = None, save: str | None = None, **kw: Any):
        super().__init__(**kw)
        self.report = report
        self.group = group
        self.save = save

    def runtest(self) -> None:
        g = self.group
        if g is None:
            if not self.report.passed:
                raise LtfFailure(self.report.summary())
            return
        if g.verdict == "fails":
            where = ""
            if self.save:
                d = Path(self.save)
                d.mkdir(parents=True, exist_ok=True)
                path = g.failure.save(d / f"{self.name.replace(':', '-').replace(' ', '_')}.json")
                where = f"\n  minimal case saved to {path} (replay: oracles.replay(factory, {str(path)!r}))"
            case = json.dumps(g.failure.to_json()["case"]["shape"])
            raise LtfFailure(f"{g}\n  shape {case}{where}")

    def repr_failure(self, excinfo: Any, style: Any = None) -> str:
        if isinstance(excinfo.value, LtfFailure):
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Any, int, str]:
        return self.path, 0, self.name


class LtfFailure(AssertionError):
    """A failing group (its message is the report line, not a traceback)."""


def _slug(s: str) -> str:
    return "".join(c if c.isalnum() or c in "-_.=<>~" else "_" for c in s)[:60]


def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config, items: list[pytest.Item]) -> None:
    spec = config.getoption("--ltf-factory")
    if not spec:
        return
    from estimators.errors import InputError
    from oracles.conformance.campaign import check
    from oracles.conformance.conform import load_factory

    try:
        factory = load_factory(spec)
        report = check(
            factory,
            config.getoption("--ltf-algorithm"),
            cases=config.getoption("--ltf-cases"),
            seed=config.getoption("--ltf-seed"),
            n=config.getoption("--ltf-n"),
            p=config.getoption("--ltf-p"),
            P0=config.getoption("--ltf-P0"),
            theta0=config.getoption("--ltf-theta0"),
            precision=config.getoption("--ltf-precision"),
            laws=not config.getoption("--ltf-no-laws"),
            rules=not config.getoption("--ltf-no-rules"),
            weaknesses=not config.getoption("--ltf-strict"),
        )
    except InputError as exc:
        raise pytest.UsageError(f"--ltf-factory / --ltf-*: {exc}") from None
    alg = report.algorithm
    save = config.getoption("--ltf-save")
    new: list[pytest.Item] = [LtfItem.from_parent(session, name=f"ltf[{alg}]::campaign", report=report, save=save)]
    for g in report.groups:
        tier = "fails" if g.verdict == "fails" else "weak"
        name = f"ltf[{alg}]::{tier}:{_slug(g.cause)}:{_slug(g.regime)}"
        new.append(LtfItem.from_parent(session, name=name, report=report, group=g, save=save))
    items.extend(new)
    config.stash[_REPORT] = report


_REPORT = pytest.StashKey[Any]()


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    report = config.stash.get(_REPORT, None)
    if report is not None:
        terminalreporter.write_sep("-", "learning-to-forget conformance")
        terminalreporter.write_line(report.summary())
