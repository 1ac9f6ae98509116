"""The boundary between science and orchestration, and the import graph, checked on the source (docs/style.md §1)."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "gaitstats"
#: Science: may import each other, never the orchestration or the command line.
SCIENCE = ("io", "signals", "metrics", "stats", "impedance", "figures", "nonlinear.py", "conventions.py",
           "errors.py")
ORCHESTRATION = ("gaitstats.workflow", "gaitstats.commands", "gaitstats.cli")

def _module_name(path: Path, package: Path) -> str:
    """The dotted name of a module file under ``package`` (a package's by its ``__init__.py``)."""
    parts = path.relative_to(package.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imported_names(path: Path, module: str):
    """Every absolute name ``module`` imports, anywhere in the file (functions too), relative imports resolved.

    ``import a.b`` gives ``a.b``; ``from a.b import c`` gives ``a.b.c`` (a module or a name in ``a.b``).
    """
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                base = ".".join(parent + ([base] if base else []))
            yield from (f"{base}.{alias.name}" for alias in node.names)


def _science_files():
    for entry in SCIENCE:
        path = PACKAGE / entry
        yield from (sorted(path.rglob("*.py")) if path.is_dir() else [path])


@pytest.mark.parametrize("path", list(_science_files()), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_science_never_imports_orchestration(path):
    names = _imported_names(path, _module_name(path, PACKAGE))
    bad = [name for name in names if name.startswith(ORCHESTRATION)]
    assert not bad, f"{path.relative_to(PACKAGE)} imports {bad}; move the code to gaitstats.workflow"


def test_the_check_sees_an_import(tmp_path):
    """The scan finds every import form of the workflow package (so the test above can fail)."""
    source = tmp_path / "gaitstats" / "signals" / "probe.py"
    source.parent.mkdir(parents=True)
    source.write_text("import gaitstats.cli\nfrom gaitstats.workflow.products import write_table\n"
                      "def f():\n    from ..workflow import steps\n", encoding="utf-8")
    assert list(_imported_names(source, _module_name(source, tmp_path / "gaitstats"))) == [
        "gaitstats.cli", "gaitstats.workflow.products.write_table", "gaitstats.workflow.steps"]


# --------------------------------------------------------------------------- the import graph
def _modules(package: Path) -> dict[str, Path]:
    """Every module under ``package`` by its dotted name."""
    return {_module_name(path, package): path for path in sorted(package.rglob("*.py"))}


def _target(name: str, modules) -> str | None:
    """The module of ``modules`` that importing ``name`` runs: the longest prefix of ``name`` that is one."""
    parts = name.split(".")
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in modules:
            return ".".join(parts[:n])
    return None


def _import_graph(package: Path) -> dict[str, set[str]]:
    """Which modules of ``package`` each of its modules imports."""
    modules = _modules(package)
    graph = {}
    for module, path in modules.items():
        targets = {_target(name, modules) for name in _imported_names(path, module)}
        graph[module] = {t for t in targets if t is not None and t != module}
    return graph


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import circles of ``graph``: each strongly connected component of more than one module, sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(node):   # Tarjan's algorithm
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for succ in sorted(graph.get(node, ())):
            if succ not in index:
                visit(succ)
                low[node] = min(low[node], low[succ])
            elif succ in on_stack:
                low[node] = min(low[node], index[succ])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return sorted(found)


def test_no_import_circle():
    """No gaitstats module imports itself through others, counting imports inside functions too."""
    graph = _import_graph(PACKAGE)
    circles = _circles(graph)
    assert not circles, f"import circles among gaitstats modules: {circles}; move what they share into a module of its own"


def test_the_circle_check_sees_a_circle(tmp_path):
    """A circle through a relative import inside a function is found (so the test above can fail)."""
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("", encoding="utf-8")
    (package / "sub" / "__init__.py").write_text("", encoding="utf-8")
    (package / "sub" / "a.py").write_text("from pkg.b import f\n", encoding="utf-8")
    (package / "b.py").write_text("def f():\n    from .sub import a\n", encoding="utf-8")
    (package / "c.py").write_text("import pkg.b\n", encoding="utf-8")
    assert _circles(_import_graph(package)) == [["pkg.b", "pkg.sub.a"]]


# --------------------------------------------------------------------------- private names
def _group(name: str, package: Path) -> str:
    """The top-level subpackage of ``package`` a dotted name is in, or the package for a module directly in it.

    The modules directly in ``package`` share its private modules (``nonlinear`` uses ``_kantz_kernel``).
    """
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and (package / parts[1]).is_dir() else parts[0]


def _private_imports(package: Path) -> list[tuple[str, str]]:
    """``(importer, name)`` for each import of a private module or name from another top-level subpackage."""
    found = []
    for module, path in _modules(package).items():
        for name in _imported_names(path, module):
            parts = name.split(".")
            private = any(p.startswith("_") and not (p.startswith("__") and p.endswith("__")) for p in parts[1:])
            if parts[0] == package.name and private and _group(name, package) != _group(module, package):
                found.append((module, name))
    return sorted(set(found))


def test_no_private_import_across_packages():
    """A private module or name (``_x``) is imported only within its own top-level subpackage of gaitstats."""
    bad = list(_private_imports(PACKAGE))
    assert not bad, f"private names imported from another gaitstats package (importer, name): {bad}; make them public"


def test_the_private_check_sees_a_private_import(tmp_path):
    """Private names across subpackages are found, within one subpackage they are not (so the test above can fail)."""
    package = tmp_path / "pkg"
    for folder in ("io", "signals"):
        (package / folder).mkdir(parents=True)
        (package / folder / "__init__.py").write_text("", encoding="utf-8")
    (package / "__init__.py").write_text("__version__ = '0'\n", encoding="utf-8")
    (package / "_kernel.py").write_text("", encoding="utf-8")
    (package / "io" / "_table.py").write_text("def nan_runs(): pass\n", encoding="utf-8")
    (package / "io" / "reader.py").write_text("from ._table import nan_runs\nfrom pkg import __version__\n",
                                              encoding="utf-8")
    (package / "signals" / "filtering.py").write_text(
        "def f():\n    from pkg.io._table import nan_runs\n    from pkg.io import _table\n", encoding="utf-8")
    (package / "nonlinear.py").write_text("from pkg._kernel import f\nfrom pkg.io.reader import _helper\n",
                                          encoding="utf-8")
    assert _private_imports(package) == [("pkg.nonlinear", "pkg.io.reader._helper"),
                                         ("pkg.signals.filtering", "pkg.io._table"),
                                         ("pkg.signals.filtering", "pkg.io._table.nan_runs")]
