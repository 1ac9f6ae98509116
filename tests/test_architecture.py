"""The boundary between science and orchestration, checked on the source (docs/style.md §1)."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "gaitstats"
#: Science: may import each other, never the orchestration or the command line.
SCIENCE = ("io", "signals", "metrics", "stats", "impedance", "figures", "nonlinear.py", "conventions.py",
           "errors.py")
ORCHESTRATION = ("gaitstats.workflow", "gaitstats.commands", "gaitstats.cli")


def _imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module


def _science_files():
    for entry in SCIENCE:
        path = PACKAGE / entry
        yield from (sorted(path.rglob("*.py")) if path.is_dir() else [path])


@pytest.mark.parametrize("path", list(_science_files()), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_science_never_imports_orchestration(path):
    bad = [name for name in _imports(path) if name.startswith(ORCHESTRATION)]
    assert not bad, f"{path.relative_to(PACKAGE)} imports {bad}; move the code to gaitstats.workflow"


def test_the_check_sees_an_import(tmp_path):
    """The scan finds both import forms of the workflow package (so the test above can fail)."""
    source = tmp_path / "probe.py"
    source.write_text("import gaitstats.cli\nfrom gaitstats.workflow.products import write_table\n", encoding="utf-8")
    assert list(_imports(source)) == ["gaitstats.cli", "gaitstats.workflow.products"]
