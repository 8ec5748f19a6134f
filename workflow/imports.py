"""The project's own modules a module imports, as files (its rule's code).

A figure rule's code inputs are exactly the files of the project modules
its figure script imports, directly or through others (read from their
import statements, without importing anything): an edit to any of them,
and to no other, rebuilds the figure.
"""
from __future__ import annotations

import ast
from functools import lru_cache
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PACKAGES = ("analysis", "scripts", "workflow", "edmd")


def module_file(name: str) -> Path | None:
    """The file of a project module or package (None: not the project's)."""
    if name.split(".")[0] not in PACKAGES:
        return None
    base = REPO / Path(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _module_name(path: Path) -> str:
    rel = path.relative_to(REPO).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


@lru_cache(maxsize=None)
def _imported(path: Path) -> frozenset[str]:
    """The module names an import statement of `path` may load (each file
    parsed once: the Snakefile asks for every figure's code, and the
    figures share most of their modules)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    here = _module_name(path)
    package = here if path.name == "__init__.py" else here.rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            out.add(base)
            # `from pkg import mod` may name a submodule
            out |= {f"{base}.{alias.name}" for alias in node.names}
    return frozenset(out)


@lru_cache(maxsize=None)
def code_files(module: str) -> tuple[Path, ...]:
    """Every project file `module` needs: its own, those it imports, and
    theirs, each package's __init__ with it; sorted."""
    start = module_file(module)
    if start is None:
        raise ValueError(f"{module}: not a module of the project")
    seen, todo = set(), [start]
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        name = _module_name(path)
        parts = name.split(".")
        for k in range(1, len(parts)):
            init = module_file(".".join(parts[:k]))
            if init is not None:
                todo.append(init)
        for imported in _imported(path):
            found = module_file(imported)
            if found is not None:
                todo.append(found)
    return tuple(sorted(seen))
