"""The layout rules of the project, checked over the code itself.

* claim ``chN.topic.name`` is declared in ``theorems/thesis/chN/topic.py`` or ``theorems/thesis/chN/topic/``;
* every claim's check has a docstring in the template's layout (summary; Statement, Reading?,
  Checks, Trust, Notes? in that order);
* a claim module imports no other claim module (shared code lives in ``theorems.thesis.common``);
* the import contracts of ``pyproject.toml`` hold (import-linter: layers, and no import circle among
  the modules and subpackages of any package, deferred function-level imports included);
* no module is shadowed by a same-named attribute of its package;
* the README's "Adding claims" example is the one way the code declares a claim, and it runs.
"""

from __future__ import annotations

import ast
import contextlib
import importlib
import io
import pkgutil
import re
from pathlib import Path

import pytest

from theorems.engine import TEMPLATE_SECTIONS, Registry, claim_modules, load_all, module_of

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("estimators", "oracles", "theorems")
REG = load_all()


def test_every_claim_is_declared_in_the_module_its_id_names():
    """The id names its file: the longest prefix of its segments that is a module (``module_of``),
    and the id is a literal of that file (grep finds it; no id is computed)."""
    mods = [m.removeprefix("theorems.thesis.") for m in claim_modules()]
    wrong = []
    for c in REG:
        path = c.origin.rsplit(":", 1)[0]
        declared = path.removeprefix("theorems/thesis/").removesuffix(".py").removesuffix("/__init__").replace("/", ".")
        if module_of(c.id, mods) != declared:
            wrong.append(f"{c.id} declared at {c.origin}, its id names {module_of(c.id, mods)}")
        elif f'"{c.id}"' not in (ROOT / path).read_text():
            wrong.append(f"{c.id}: not a literal of {path} (a computed id)")
    assert not wrong, "\n".join(wrong)


def test_every_claim_documentation_is_generated_from_its_fields():
    """Statement, Checks and Trust come from the record and its sources; a person adds the title and
    notes -- never a hand-written copy of what the sources say."""
    bad = []
    for c in REG:
        heads = dict(re.findall(r"^(\w[\w ]*)\n-{3,}\n(.*?)(?=^\w[\w ]*\n-{3,}\n|\Z)", c.doc, flags=re.M | re.S))
        missing = [s for s in ("Statement", "Checks", "Trust") if not heads.get(s, "").strip()]
        undescribed = [type(s).__name__ for s in c.sources if not hasattr(s, "describe")]
        if missing or undescribed or not c.title or not c.sources:
            bad.append(f"{c.id} ({c.origin}): missing {missing}, no describe() {undescribed}, title {c.title!r}")
        if c.statement not in heads.get("Statement", ""):
            bad.append(f"{c.id}: the Statement section is not the printed statement")
        if list(heads) != [h for h in TEMPLATE_SECTIONS if h in heads]:
            bad.append(f"{c.id}: sections {list(heads)} out of order")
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


def test_the_architecture_contracts_hold():
    """The import contracts of ``pyproject.toml`` ([tool.importlinter]), checked by import-linter on
    the code's import graph (function-level imports included): the layers estimators < oracles <
    theorems.engine < theorems.maths < theorems.thesis < theorems.app, oracles.numerics below the
    conformance oracle and the excitation toolkit, and no import circle among the modules and
    subpackages of any package."""
    from importlinter.cli import lint_imports

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True, no_logo=True)
    assert status == 0, out.getvalue()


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
    section = readme.split("## Adding claims", 1)[1].split("\n## ", 1)[0]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert "claim(" in code and "@claim" not in code
    reg = Registry()
    monkeypatch.setattr(claims_module, "REGISTRY", reg)  # declare into a registry of the test's own
    exec(compile(code, "README.md", "exec"), {})  # our own README, not user input
    assert len(reg) == 1
    (c,) = list(reg)
    assert c.id.startswith("ch7.") and c.relations and c.title and "Checks" in c.doc
    from theorems.engine import run_registry

    rep = run_registry(reg, budget="quick", witness_dir=None)
    assert rep.results[0].verdict not in ("error", "unchecked"), rep.results[0].errors


@pytest.mark.parametrize(
    "pattern",
    [
        r"^\s*@claim\(",
        r"\)\(check\w*\)",
        r"\bcheck\w*\.__name__ = ",
        r"\bdef (declare|statement_claim|_declare|_params_claim)\(",
    ],
)
def test_no_second_way_to_declare_a_claim_remains(pattern):
    """One way to declare: a ``claim(...)`` record or a ``table(...)`` row -- no decorator, no loop
    that renames a function."""
    files = (ROOT / "theorems" / "thesis").rglob("*.py")
    hits = [f"{p.relative_to(ROOT)}" for p in files if re.search(pattern, p.read_text(), flags=re.M)]
    assert not hits
