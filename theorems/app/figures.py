"""The thesis's figures, reproduced: a registry of figure name -> builder, scenarios and caption.

Each :class:`Figure` is one entry of :data:`FIGURES`: its name as printed ("3.3"), the section it
belongs to, its caption as printed in the thesis, the scenarios of :mod:`estimators.scenarios` it
is drawn from with the *printed* configurations, and a builder.  The default builder
(:func:`draw_scenario`) runs the scenario with :func:`theorems.app.cmd_simulate.run_scenario` and
draws it with :func:`theorems.app.cmd_simulate.plot` (``theta_k`` against the true values, the
eigenvalues of ``P_k`` with the covariance bounds), one row per configuration.

Labelled variants are derived, not listed: where a printed configuration breaks a hypothesis of
its theorem (``EstimatorConfig.violated``, e.g. the chapter-3 examples' ``P_0 = 100 I`` against
(3.8) or (3.16)), the scenario's variants of that configuration (keys ``<printed>@<what>``, such as
``efra@nu``) are drawn beside it, marked as variants.

The claims measured on a figure come from the code too (:func:`claims_on`): a claim is measured on
a figure when its checks run one of the figure's scenarios (:func:`scenario_runs`: the scenario and
configuration keys of its ``ScenarioRuns`` sources and of its simulation relations) on
configurations the figure draws.  A figure that is not drawn from a scenario may name its claims
with ``claims=``.

A figure that cannot be drawn yet is registered with ``pending=`` (the reason): ``ltf reproduce``
prints "not available yet: <reason>" for it.  Figures 7.2-7.4 are drawn by
:func:`draw_window_diagram` (the certificates of a sequence of chapter 7), the chapter-8 examples by
:func:`draw_sgd_scenario`; a chapter registers a figure with one :class:`Figure` entry (see the
README, "ltf reproduce").
"""

from __future__ import annotations

import functools
import importlib
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

__all__ = [
    "Figure",
    "FIGURES",
    "FigureError",
    "register",
    "figure",
    "draw_scenario",
    "scenario_runs",
    "claims_on",
    "figures_of",
]


class FigureError(ValueError):
    """An unknown figure name, or a figure that cannot be drawn here (the message says why)."""


#: builder(figure, out, *, seed, horizon) -> the file written
Builder = Callable[..., Path]


@dataclass(frozen=True)
class Figure:
    """One figure of the thesis and how to draw it.

    Attributes
    ----------
    name : str
        As printed: ``"3.3"`` for Figure 3.3; ``"8.ex3"`` for chapter 8's Example 3 (no figure is printed).
    chapter : int
    section : str
        The section whose text describes it.
    caption : str
        The caption as printed in the thesis text (checked against it by the tests).
    scenarios : mapping of str to tuple of str
        Scenario name -> the printed configurations drawn (keys of ``Scenario.estimators()``);
        the labelled variants are derived (:meth:`configurations`).
    builder : callable or str
        ``builder(figure, out, *, seed, horizon) -> Path``, or ``"module:function"`` resolved when
        drawing; default :func:`draw_scenario`.
    claims : tuple of str
        Claim ids measured on a figure not drawn from a scenario, or prefixes ending in ``"."`` (every
        claim whose id starts with it); the others are found from the code.
    pending : str
        Non-empty when the figure is not available yet: the reason.
    """

    name: str
    chapter: int
    section: str
    caption: str
    scenarios: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    builder: Builder | str | None = None
    claims: tuple[str, ...] = ()
    pending: str = ""

    @property
    def available(self) -> bool:
        return not self.pending

    @property
    def title(self) -> str:
        if re.fullmatch(r"\d+\.\d+", self.name):
            return f"Figure {self.name}"
        m = re.fullmatch(r"\d+\.ex(\d+)", self.name)
        return f"Chapter {self.chapter}, Example {m.group(1)}" if m else f"Chapter {self.chapter}, {self.name}"

    @property
    def anchor(self) -> str:
        """The fragment naming it on the site's figures page."""
        return "figure-" + self.name

    def configurations(self, scenario: str) -> list[tuple[str, str]]:
        """``(key, why)`` pairs drawn for ``scenario``: each printed configuration (``why`` empty),
        followed, where it breaks a hypothesis of its theorem, by the scenario's labelled variants of
        it (``key@...``) with ``why`` naming the hypotheses the printed one breaks."""
        from estimators.scenarios import scenario as get

        sc = get(scenario)
        configs = sc.estimators()
        out: list[tuple[str, str]] = []
        for key in self.scenarios[scenario]:
            out.append((key, ""))
            broken = configs[key].violated(sc.P0)
            if broken:
                for other in configs:
                    if other.startswith(key + "@"):
                        out.append((other, f"the printed {key} breaks " + "; ".join(broken)))
        return out

    def drawn_keys(self, scenario: str) -> set[str]:
        return {k for k, _ in self.configurations(scenario)}

    def build(self, out: str | Path, *, seed: int = 0, horizon: int | None = None) -> Path:
        """Draw the figure to ``out`` (the suffix chooses the format)."""
        if self.pending:
            raise FigureError(f"{self.title}: not available yet: {self.pending}")
        b = self.builder or draw_scenario
        if isinstance(b, str):
            module, _, attr = b.partition(":")
            b = getattr(importlib.import_module(module), attr)
        return b(self, Path(out), seed=seed, horizon=horizon)


FIGURES: dict[str, Figure] = {}


def register(fig: Figure) -> Figure:
    """Add a figure to :data:`FIGURES` (a name registered twice is an error)."""
    if fig.name in FIGURES:
        raise FigureError(f"figure {fig.name!r} registered twice")
    if not fig.caption.strip():
        raise FigureError(f"figure {fig.name!r}: empty caption")
    if not fig.pending and fig.builder is None and len(fig.scenarios) != 1:
        raise FigureError(f"figure {fig.name!r}: the default builder draws exactly one scenario")
    FIGURES[fig.name] = fig
    return fig


def figure(name: str) -> Figure:
    """The figure called ``name`` ("3.3", "Figure 3.3", "fig3.3"); unknown names list the known ones."""
    key = re.sub(r"^(figure|fig\.?)\s*", "", name.strip(), flags=re.I)
    if key in FIGURES:
        return FIGURES[key]
    raise FigureError(f"unknown figure {name!r}; known figures: {', '.join(FIGURES)}")


# ---- the default builder -------------------------------------------------------------------------------
def draw_scenario(fig: Figure, out: Path, *, seed: int = 0, horizon: int | None = None) -> Path:
    """Run the figure's scenario (its printed configurations and derived variants) and draw it with
    :func:`theorems.app.cmd_simulate.plot`; variant rows are titled as such."""
    from theorems.app.cmd_simulate import plot, run_scenario

    (name,) = fig.scenarios
    drawn = fig.configurations(name)
    result = run_scenario(name, [k for k, _ in drawn], seed=seed, horizon=horizon)
    variant = dict(drawn)
    broken = {k.partition("@")[0] for k, why in drawn if why}

    def title(key: str) -> str:
        if variant[key]:
            return f"{key} [labelled variant, not the thesis]"
        return f"{key} [as printed: breaks a hypothesis]" if key in broken else key

    runs = [replace(r, key=title(r.key)) for r in result.runs]
    sc = result.scenario
    shortened = "" if horizon is None or horizon >= sc.horizon else f" -- horizon shortened from {sc.horizon}"
    title = f"{fig.title} reproduced: {sc.title}{shortened}"
    return plot(replace(result, scenario=replace(sc, title=title), runs=runs), out)


def draw_sgd_scenario(fig: Figure, out: Path, *, seed: int = 0, horizon: int | None = None, scenario: str) -> Path:
    """A chapter-8 example (no figure is printed): run its scenario of
    :data:`estimators.scenarios.SGD_SCENARIOS` -- the printed step sizes and the labelled variants -- and
    draw the error ``||x_k - x*||`` and the step sizes against their bounds with
    :func:`theorems.app.cmd_simulate.plot_sgd`."""
    from theorems.app.cmd_simulate import plot_sgd, run_sgd_scenario

    return plot_sgd(run_sgd_scenario(scenario, seed=seed, horizon=horizon), out)


def draw_window_diagram(fig: Figure, out: Path, *, seed: int = 0, horizon: int | None = None, spec: str) -> Path:
    """A window diagram of chapter 7 (Figures 7.2-7.4): decide the family given by ``spec`` (a JSON
    sequence of :mod:`oracles.excitation.sequences`), build its certificate document with the RLS
    consequence and draw it with :func:`oracles.excitation.plot.plot_document` (its windows are the
    certificates' own: GPE's windows ``k..k+N_k`` that overlap, WPE's disjoint BIP windows)."""
    import json

    from oracles.excitation import decide, document, from_json
    from oracles.excitation.plot import plot_document
    from oracles.excitation.rls_consequence import consequence
    from oracles.outputs import temporary_folder, write_output

    fam = from_json(json.loads(spec), "figure")
    certs = decide(fam).certificates
    doc = document(fam, certs, extra={"consequence": consequence(fam, certs, K=horizon or 48)})
    with temporary_folder(prefix="ltf-figure-") as tmp:  # drawn in a folder of ours, then written by the rules
        drawn = plot_document(doc, tmp / Path(out).name, K=min(horizon or 48, 120))
        return write_output(out, drawn.read_bytes(), what="--out")


# ---- the claims measured on a figure -------------------------------------------------------------------
def _scenario_of(obj: Any) -> tuple[str, frozenset[str]] | None:
    s, keys = getattr(obj, "scenario", None), getattr(obj, "keys", None)
    if isinstance(s, str) and isinstance(keys, tuple) and all(isinstance(k, str) for k in keys):
        return s, frozenset(keys)
    return None


def _from_function(fn: Any, depth: int = 3) -> set[tuple[str, frozenset[str]]]:
    """Scenario runs a relation's function is bound to (through the engine's hypothesis guards)."""
    out: set[tuple[str, frozenset[str]]] = set()
    hit = _scenario_of(getattr(fn, "__self__", None))
    if hit:
        out.add(hit)
    if depth > 0:
        for cell in getattr(fn, "__closure__", None) or ():
            try:
                v = cell.cell_contents
            except ValueError:  # an empty cell
                continue
            if callable(v):
                out |= _from_function(v, depth - 1)
    return out


def scenario_runs(c: Any) -> set[tuple[str, frozenset[str]]]:
    """``(scenario, configuration keys)`` that a claim's checks run: from its ``ScenarioRuns``-like
    sources (``printed = (scenario, keys, ...)``, ``runs = ((seed relation, inputs), ...)``) and the
    simulation relations among its ``relations`` (functions bound to an object with ``scenario`` and
    ``keys``)."""
    out: set[tuple[str, frozenset[str]]] = set()
    for src in c.sources:
        printed = getattr(src, "printed", None)
        if isinstance(printed, tuple) and len(printed) >= 2 and isinstance(printed[0], str):
            out.add((printed[0], frozenset(printed[1])))
        for item in getattr(src, "runs", None) or ():
            hit = _scenario_of(item[0] if isinstance(item, tuple) else item)
            if hit:
                out.add(hit)
    for rel in c.relations.values():
        out |= _from_function(rel.fn)
    return out


def _measured_on(fig: Figure, runs: Iterable[tuple[str, frozenset[str]]]) -> bool:
    from estimators.scenarios import scenario as get

    for name, keys in runs:
        if name not in fig.scenarios:
            continue
        own = keys & set(get(name).estimators())  # configurations the text names beside a scenario's are not drawn
        if own and own <= fig.drawn_keys(name):
            return True
    return False


def claims_on(fig: Figure, registry: Iterable[Any]) -> list[str]:
    """Ids of the claims measured on ``fig``: those whose checks run its scenarios on configurations it
    draws (every configuration of the scenario that the claim runs is drawn), plus ``fig.claims``."""
    registry = list(registry)
    ids = [c.id for c in registry if fig.scenarios and _measured_on(fig, scenario_runs(c))]
    for entry in fig.claims:  # an id, or a prefix ending in "." (every claim of that example)
        more = [c.id for c in registry if c.id.startswith(entry)] if entry.endswith(".") else [entry]
        ids += [i for i in more if i not in ids]
    return ids


def figures_of(registry: Iterable[Any], figures: Iterable[Figure] | None = None) -> dict[str, list[str]]:
    """Figure name -> ids of the claims measured on it, for every registered figure."""
    claims = list(registry)
    return {f.name: claims_on(f, claims) for f in (FIGURES.values() if figures is None else figures)}


# ---- the figures of the thesis ---------------------------------------------------------------------------

for _fig in (
    Figure(
        "3.1",
        3,
        "3.8",
        "Example 1: MRLS with coefficients that closely approximate RLS. (a) shows the parameter estimates and "
        "their true values; (b) shows the eigenvalues of the covariance matrix with the MRLS covariance bounds.",
        {"example1": ("rls", "mrls-3.45")},
    ),
    Figure(
        "3.2",
        3,
        "3.8",
        "Example 1: MRLS with coefficients that differ significantly from RLS. (a) shows the parameter estimates "
        "and their true values; (b) shows the eigenvalues of the covariance matrix with the MRLS covariance bounds.",
        {"example1": ("rls", "mrls-3.46")},
    ),
    Figure(
        "3.3",
        3,
        "3.9",
        "Example 2: Sudden change of parameters. (a) shows the parameter estimates and their true values; (b) "
        "shows the eigenvalues of the covariance matrix with the EFRA and MRLS covariance bounds.",
        {"example2": ("rls", "efra", "mrls")},
    ),
    Figure(
        "3.4",
        3,
        "3.10",
        "Example 3: Loss of persistency at  $k = 10,000$ . (a) shows the parameter estimates with the true values "
        "shown by blue dashed lines; (b) shows the eigenvalues of the covariance matrix with EFRA covariance "
        "bounds (red dashed) and MRLS covariance bounds (blue dashed).",
        {"example3": ("rls", "efra", "mrls")},
    ),
    Figure(
        "4.1",
        4,
        "4.7",
        "The parameter estimate  $\\theta_k$  given by VRF with  $\\beta_k$  defined by (4.28) reconverges after an "
        "abrupt change in the system as guaranteed by Theorem 4. In contrast, The parameter estimate given by "
        "CRF with  $\\lambda = 0.99$  requires many samples to reconverge.",
        {"sec4.7": ("vrf", "crf")},
    ),
    Figure(
        "4.2",
        4,
        "4.7",
        "The parameter estimate  $\\theta_k$  given by VRF with  $\\beta_k$  defined by (4.29) reconverges after an "
        "abrupt change in the system with noisy measurements. In contrast, the parameter estimate given by CRF "
        "with  $\\lambda = 0.99$  requires many samples to reconverge.",
        {"sec4.7-noisy": ("vrf", "crf")},
    ),
    Figure(
        "6.1",
        6,
        "6.6",
        "Parameter estimates  $\\theta_k$ , spectrum of  $P_k$ , and spectrum of  $B_k$  given by RLS-CRF and "
        "RLS-VDF with  $\\lambda = 0.99$  and by RLS-VRDF with  $\\beta_k$  defined by (6.36). Intervals where the "
        "input is persistently exciting are shaded in light green, while the interval where persistency is lost "
        "is shaded in light red. The input and output signals are shown in the middle of the bottom figure for "
        "reference.",
        {"sec6.6": ("crf", "vdf", "vrdf")},
    ),
    Figure(
        "7.2",
        7,
        "7.5",
        "A GPE-1/GPE-2 sequence showing several summation windows. In contrast to PE, the window length and lower "
        "bound are allowed to vary based on the position of the window in the sequence. The GPE-1 and GPE-2 "
        "conditions completely relax the uniformity in  $N$  and  $\\alpha$  demanded by PE, but lose sufficiency "
        "for guaranteeing GAS by doing so.",
        builder=functools.partial(
            draw_window_diagram,
            spec='{"type": "family", "n": 1, "terms": [{"kind": "smooth", "weight": "1/(k+1)^2", "repeat": 2}]}',
        ),
        claims=("ch7.gpe.",),
    ),
    Figure(
        "7.3",
        7,
        "7.5",
        "The first five summation windows defined by  $N_k = k + 1$  for the GPE-2 sequence  $1, 1, 1/2^2, 1/2^2, "
        "1/3^2, 1/3^2, \\dots$ . Note the overcounting-like effect due to the intersecting windows.",
        builder=functools.partial(
            draw_window_diagram,
            spec='{"type": "family", "n": 1, "terms": [{"kind": "smooth", "weight": "1/(k+1)^2", "repeat": 2}]}',
        ),
        claims=("ch7.gpe.gpe2-example", "ch7.gpe.figure73"),
    ),
    Figure(
        "7.4",
        7,
        "7.5",
        "A WPE sequence showing several summation windows. Like GPE-1 and 2, but unlike PE, the window length and "
        "lower bound values are allowed to vary based on their position in the sequence. However, unlike GPE-1 "
        "and 2, WPE does not allow intersections between the windows. This diagram assumes that the  $n$ th "
        "window  $W_n$  begins at the  $k$ th element of the sequence.",
        builder=functools.partial(
            draw_window_diagram,
            spec='{"type": "family", "n": 1, "terms": [{"kind": "pulse", "at": "m*(m+3)/2", "weight": "1"}]}',
        ),
        claims=("ch7.wpe.",),
    ),
    Figure(
        "8.ex2",
        8,
        "8.6",
        "**Example 2.** Considering the cost set and sequence of Example 1, for all  $k \\in \\mathbb{N}_0$ , let  "
        "$\\mu_k = \\min(1, \\lambda_{\\max}^{-1}(A))$ , and let  "
        "$(U_k) = (\\{0, 1\\}, \\{2, 3\\}, \\{4, 5\\}, \\dots)$ . "
        "Then Theorem 14 implies that  $x^* = 0$  is the GAS equilibrium of (8.5)–(8.6).",
        builder=functools.partial(draw_sgd_scenario, scenario="ch8-example2"),
        claims=("ch8.ex2.",),
    ),
    Figure(
        "8.ex3",
        8,
        "8.6",
        "**Example 3.** Let  $\\theta = [1 \\ 2]^T$ , and, for all  $k \\in \\mathbb{N}_0$ , define",
        builder=functools.partial(draw_sgd_scenario, scenario="ch8-example3"),
        claims=("ch8.ex3.",),
    ),
    Figure(
        "8.ex4",
        8,
        "8.6",
        "**Example 4.** Let  $\\theta \\in \\mathbb{R}^n$ , let  $N_w \\geq 0$ , let  $(\\phi_k) \\subset "
        "\\mathbb{R}^{p \\times n}$  be weakly ultimately positive, and assume that  $\\beta \\triangleq \\sup_{j "
        "\\geq 0} \\lambda_{\\max}(\\phi_j^T \\phi_j) < \\infty$ .",
        builder=functools.partial(draw_sgd_scenario, scenario="ch8-example4"),
        claims=("ch8.ex4.",),
    ),
):
    register(_fig)
del _fig
