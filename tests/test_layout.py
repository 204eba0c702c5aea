"""The layout rules of the project, checked over the code itself.

* claim ``chN.topic.name`` is declared in ``theorems/thesis/chN/topic.py`` or ``theorems/thesis/chN/topic/``;
* every claim's check has a docstring in the template's layout (summary; Statement, Reading?,
  Checks, Trust, Notes? in that order);
* a claim module imports no other claim module (shared code lives in ``theorems.thesis.common``);
* no import cycle among the project's modules, deferred (function-level) imports included;
* no module is shadowed by a same-named attribute of its package;
* the README's "Adding claims" example is the one way the code declares a claim, and it runs.
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
import re
from pathlib import Path

import pytest

from theorems.engine import TEMPLATE_SECTIONS, Registry, claim_modules, load_all

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("estimators", "oracles", "theorems")
REG = load_all()


def test_every_claim_is_declared_where_its_id_says():
    wrong = []
    for c in REG:
        chapter, topic = c.id.split(".")[:2]
        path = c.origin.rsplit(":", 1)[0]
        if not (
            path == f"theorems/thesis/{chapter}/{topic}.py" or path.startswith(f"theorems/thesis/{chapter}/{topic}/")
        ):
            wrong.append(f"{c.id} declared at {c.origin}")
    assert not wrong


def test_every_check_docstring_follows_the_template():
    bad = []
    for c in REG:
        heads = re.findall(r"^(\w[\w ]*)\n-{3,}$", c.doc, flags=re.M)
        if not c.doc or c.doc.startswith(tuple(TEMPLATE_SECTIONS)):
            bad.append(f"{c.id}: no summary line")
            continue
        missing = [s for s in ("Statement", "Checks", "Trust") if s not in heads]
        unknown = [h for h in heads if h not in TEMPLATE_SECTIONS]
        order = [h for h in heads if h in TEMPLATE_SECTIONS]
        if missing or unknown or order != sorted(order, key=TEMPLATE_SECTIONS.index) or len(set(heads)) != len(heads):
            bad.append(f"{c.id} ({c.origin}): sections {heads}, missing {missing}, unknown {unknown}")
    assert not bad, "\n".join(bad)


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for p in (ROOT / pkg).rglob("*.py"):
            parts = p.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = p
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """Project modules ``name`` imports anywhere (top level and inside functions)."""
    tree = ast.parse(path.read_text())
    found: set[str] = set()
    for node in ast.walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                pkg = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
                pkg = pkg[: len(pkg) - (node.level - 1)]
                base = ".".join([*pkg, base] if base else pkg)
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        for t in targets:
            parts = t.split(".")
            for i in range(len(parts), 0, -1):
                m = ".".join(parts[:i])
                if m in MODULES:
                    if m != name and not name.startswith(m + "."):  # a package's own ancestors are always imported
                        found.add(m)
                    break
    return found


def test_no_import_cycles():
    graph = {m: _imports(m, p) for m, p in MODULES.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    cycles: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    assert not cycles


def test_claim_modules_import_no_other_claim_module():
    claim_mods = set(claim_modules())
    bad = []
    for m in claim_mods:
        for dep in _imports(m, MODULES[m]):
            if dep in claim_mods and not m.startswith(dep + "."):
                bad.append(f"{m} imports {dep}")
    assert not bad


def test_no_module_is_shadowed_by_an_attribute_of_its_package():
    bad = []
    for name, path in MODULES.items():
        if path.name != "__init__.py":
            continue
        pkg = importlib.import_module(name)
        for info in pkgutil.iter_modules(pkg.__path__):
            if hasattr(pkg, info.name):
                attr = getattr(pkg, info.name)
                if getattr(attr, "__name__", None) != f"{name}.{info.name}":
                    bad.append(f"{name}.{info.name} is shadowed by {attr!r}")
    assert not bad


def test_the_readme_example_is_the_one_way_and_runs(monkeypatch):
    import theorems.engine.claims as claims_module

    readme = (ROOT / "README.md").read_text()
    section = readme.split("### Adding claims", 1)[1].split("\n## ", 1)[0]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert "@claim(" in code
    reg = Registry()
    monkeypatch.setattr(claims_module, "REGISTRY", reg)  # declare into a registry of the test's own
    exec(compile(code, "README.md", "exec"), {})  # our own README, not user input
    assert len(reg) == 1
    (c,) = list(reg)
    assert c.id.startswith("ch7.") and c.relations and c.doc
    from theorems.engine import run_registry

    rep = run_registry(reg, budget="quick", witness_dir=None)
    assert rep.results[0].verdict not in ("error", "unchecked"), rep.results[0].errors


@pytest.mark.parametrize("helper", ["declare", "statement_claim", "_declare", "_params_claim"])
def test_no_second_way_to_declare_a_claim_remains(helper):
    hits = [p for p in (ROOT / "theorems").rglob("*.py") if re.search(rf"\bdef {helper}\(", p.read_text())]
    assert not hits
