"""
The package's import graph, read from its source with ``ast``: statements at module level and inside functions alike,
since a function-level import still ties the two modules together.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = "sb3_hindsight"
ROOT = Path(__file__).resolve().parents[1] / PACKAGE


def module_name(path: Path) -> str:
    """
    :param path: a ``.py`` file of the package
    :return: its dotted module name (a package's ``__init__.py`` is the package)
    """
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(path): path for path in sorted(ROOT.rglob("*.py"))}


def imported(module: str) -> list[tuple[str, str | None]]:
    """
    :param module: a module of the package
    :return: ``(imported module of the package, imported name or None)`` for each import statement in it; ``from
        package import submodule`` counts as an import of the submodule
    """
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    edges: list[tuple[str, str | None]] = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            edges += [(alias.name, None) for alias in node.names if alias.name in MODULES]
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            source = ".".join(part for part in (base, node.module) if part)
            for alias in node.names:
                if f"{source}.{alias.name}" in MODULES:
                    edges.append((f"{source}.{alias.name}", None))
                elif source in MODULES:
                    edges.append((source, alias.name))
    return edges


GRAPH = {module: sorted({target for target, _ in imported(module)} - {module}) for module in MODULES}


def find_cycle() -> list[str] | None:
    """:return: the modules of one import cycle (the first repeated at the end), or ``None``"""
    done: set[str] = set()

    def visit(module: str, stack: list[str]) -> list[str] | None:
        if module in stack:
            return [*stack[stack.index(module) :], module]
        if module in done:
            return None
        for target in GRAPH[module]:
            cycle = visit(target, [*stack, module])
            if cycle is not None:
                return cycle
        done.add(module)
        return None

    for module in MODULES:
        cycle = visit(module, [])
        if cycle is not None:
            return cycle
    return None


def subpackage(module: str) -> str:
    """:return: the package's first-level part that holds ``module`` (a top-level module is its own)"""
    return ".".join(module.split(".")[:2])


def test_the_graph_sees_the_package():
    assert {f"{PACKAGE}.evaluation", f"{PACKAGE}.experiments.cli", f"{PACKAGE}.hpg.hpg"} <= set(MODULES)
    assert f"{PACKAGE}.hpg" in GRAPH[PACKAGE]


def test_no_import_cycle():
    cycle = find_cycle()
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_evaluation_does_not_import_the_experiments():
    experiments = f"{PACKAGE}.experiments"
    assert [target for target in GRAPH[f"{PACKAGE}.evaluation"] if subpackage(target) == experiments] == []


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_name_from_another_subpackage(module):
    private = [
        f"{target}.{name}"
        for target, name in imported(module)
        if name is not None and name.startswith("_") and subpackage(target) != subpackage(module)
    ]
    assert private == []
