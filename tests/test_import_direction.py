"""The package's imports go one way where it matters: the ahead-of-time build, its check and
the loader that the kernels use form no circle, and file recognition lives beside the readers
(``granular_cg.io``), not in the command line."""

from __future__ import annotations

import ast
from pathlib import Path

import granular_cg

ROOT = Path(granular_cg.__file__).parent


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def import_graph() -> dict[str, set[str]]:
    """Module -> the granular_cg modules it imports anywhere (top level or in a function)."""
    modules = {_module_name(p): p for p in ROOT.rglob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                subs = [f"{node.module}.{a.name}" for a in node.names]
                targets = [s for s in subs if s in modules] or [node.module]
            graph[name].update(t for t in targets if t in modules and t != name)
    return graph


def strongly_connected(graph: dict[str, set[str]], start: str) -> set[str]:
    """The modules that ``start`` reaches and that reach ``start`` back."""
    def reach(g: dict[str, set[str]]) -> set[str]:
        seen, todo = {start}, [start]
        while todo:
            for m in g[todo.pop()]:
                if m not in seen:
                    seen.add(m)
                    todo.append(m)
        return seen

    reverse: dict[str, set[str]] = {m: set() for m in graph}
    for m, targets in graph.items():
        for t in targets:
            reverse[t].add(m)
    return reach(graph) & reach(reverse)


def test_the_ahead_of_time_build_has_one_direction():
    graph = import_graph()
    for module in ("granular_cg.aot", "granular_cg.aot_build", "granular_cg.aot_check",
                   "granular_cg.jitstart"):
        circle = strongly_connected(graph, module)
        assert circle == {module}, f"{module} is on an import circle: {sorted(circle)}"
    # the loader that every kernel call reaches imports nothing of the engine
    assert graph["granular_cg.aot"] <= {"granular_cg.jitcache"}
    assert "granular_cg.aot_build" not in graph["granular_cg.jitstart"]


def test_file_recognition_lives_beside_the_readers():
    graph = import_graph()
    io_modules = [m for m in graph if m.startswith("granular_cg.io")]
    assert "granular_cg.io.recognize" in io_modules and "granular_cg.io.describe" in io_modules
    for m in io_modules:
        assert not any(t.startswith("granular_cg.cli") for t in graph[m]), m
    assert "granular_cg.cli.info" not in graph["granular_cg.cli.export"]
    info_defs = {n.name for n in ast.parse((ROOT / "cli" / "info.py").read_text()).body
                 if isinstance(n, ast.FunctionDef)}
    assert not info_defs & {"kind_of", "describe", "describe_dump", "truncations"}
