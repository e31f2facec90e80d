"""The package stays readable as its reader meets it: the shape the legibility measure asks for.

The same rules as ``../shared/tools/legibility.py``, over every module of the package (the
plotting subpackage included): no line over 110 characters, no function over 50 lines, no
private name reached across modules, and Newton's update on one line of ``ik.py``.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "planar_arm"
MODULES = sorted(PACKAGE.rglob("*.py"))


def module_id(path):
    return str(path.relative_to(PACKAGE))


@pytest.mark.parametrize("path", MODULES, ids=module_id)
def test_no_line_is_wider_than_110_characters(path):
    wide = [i for i, line in enumerate(path.read_text().splitlines(), 1) if len(line) > 110]
    assert not wide, f"{module_id(path)}: lines {wide} are longer than 110 characters"


@pytest.mark.parametrize("path", MODULES, ids=module_id)
def test_no_function_is_longer_than_50_lines(path):
    tree = ast.parse(path.read_text())
    long = [f"{node.name} ({node.end_lineno - node.lineno + 1} lines)" for node in ast.walk(tree)
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
            and node.end_lineno - node.lineno + 1 > 50]
    assert not long, f"{module_id(path)}: {', '.join(long)}"


def private(name):
    return name.startswith("_") and not name.startswith("__")


@pytest.mark.parametrize("path", MODULES, ids=module_id)
def test_no_private_name_is_reached_across_modules(path):
    reached = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Attribute) and private(node.attr):
            base = node.value
            own = isinstance(base, ast.Name) and base.id in ("self", "cls")
            if isinstance(base, (ast.Name, ast.Attribute)) and not own:
                reached.append(f"line {node.lineno}: .{node.attr}")
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            reached += [f"line {node.lineno}: import {a.name}" for a in node.names if private(a.name)]
    assert not reached, f"{module_id(path)}: {', '.join(reached)}"


def test_newtons_update_is_one_line_of_ik_and_the_loop_calls_both_steps():
    tree = ast.parse((PACKAGE / "ik.py").read_text())
    updates = [ast.unparse(node) for node in ast.walk(tree) if isinstance(node, ast.Assign)
               and ast.unparse(node).replace(" ", "") == "q=q+alpha*dq"]
    called = {getattr(node.func, "id", getattr(node.func, "attr", "")) for node in ast.walk(tree)
              if isinstance(node, ast.Call)}
    assert updates == ["q = q + alpha * dq"]
    assert {"newton_step", "gradient_step"} <= called
