"""House rules the review checks, checked on every run: no function of the package over 60 lines."""

from __future__ import annotations

import ast
from pathlib import Path

import sumo_acc

LIMIT = 60  # lines per function, decorators excluded (docs/cli.md, "House rules")


def _long_functions(root: Path) -> list[str]:
    out = []
    for path in sorted(root.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > LIMIT:
                    where = f"{path.relative_to(root.parent)}:{node.lineno}"
                    out.append(f"{where} {node.name} {length}")
    return out


def test_no_function_is_over_the_limit() -> None:
    assert _long_functions(Path(sumo_acc.__file__).parent) == []


def test_the_check_finds_a_long_function(tmp_path: Path) -> None:
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    body = "\n".join(f"    x{i} = {i}" for i in range(LIMIT))
    (pkg / "m.py").write_text(f"def long():\n{body}\n\n\ndef short():\n    return 1\n")
    assert _long_functions(pkg) == [f"pkg/m.py:1 long {LIMIT + 1}"]
