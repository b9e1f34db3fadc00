"""`--standalone`: a generated Python module that runs on plain CPython, without ib2c.

The module's only tie to ib2c is `ib2c.library.mathfn` (and library skills, which are
refused). The functions of `mathfn` the module calls, with the helpers and constants they
use in turn, are copied into it from `mathfn`'s own source (names prefixed `_mathfn_`, so
they cannot meet the module's), docstrings dropped: the same statements, so the same bits.
"""

from __future__ import annotations

import ast
import inspect
import re

from ib2c.codegen.errors import CodegenError
from ib2c.library import mathfn

_IMPORT = "from ib2c.library import mathfn as _m\n"
_SKILL_IMPORT = "from ib2c.library.skill import BehaviourSkill as _BehaviourSkill\n"
_BINDING = re.compile(r"^_(\w+) = _m\.(\w+)\n", re.MULTILINE)
PREFIX = "_mathfn_"


def standalone(text: str, network: str) -> str:
    """The module `text` with the `mathfn` functions it calls copied in.

    Raises:
        CodegenError: the module imports something else of ib2c (a library skill) or
            numpy, neither of which plain CPython has.
    """
    text = text.replace(_SKILL_IMPORT, "", 1)
    if "import numpy" in text:
        raise CodegenError(f"--standalone: `{network}` needs numpy (vector ports of skills "
                           "or --vectorise), which plain CPython lacks")
    if _IMPORT not in text:
        raise AssertionError("the generated module no longer imports mathfn as expected")
    bindings = {alias: name for alias, name in _BINDING.findall(text)}
    body = _BINDING.sub("", text)
    used = sorted(name for alias, name in bindings.items()
                  if re.search(rf"\b_{alias}\b", body.replace(_IMPORT, "")))
    skills = re.findall(r"^from ib2c\.library\.([\w.]+) import (\w+)", body, re.MULTILINE)
    if skills:
        raise CodegenError(
            f"--standalone: `{network}` uses library skills ("
            f"{', '.join(f'{cls} of ib2c.library.{module}' for module, cls in skills)}), which "
            "cannot be vendored: they are classes built on the library's Module, Signature and "
            "registry, not small functions like mathfn's; run the module where ib2c is "
            "installed (`pip install ib2c`, no extras needed)")
    lines = ["\n# ib2c.library.mathfn: the functions this module calls, with what they use",
             "# (--standalone), so that it runs without ib2c",
             vendored_source(used)]
    lines += [f"_{alias} = {PREFIX}{name}" for alias, name in bindings.items() if name in used]
    block = "\n".join(lines) + "\n"
    # the bindings stood right after the imports; the vendored block takes their place
    start = text.index(_IMPORT)
    head = text[:start]
    tail = _BINDING.sub("", text[start + len(_IMPORT):])
    result = head + tail.replace("\n\n# (file name, sha256)", f"\n{block}\n# (file name, "
                                 "sha256)", 1)
    if "_m." in result.replace(PREFIX, ""):
        raise AssertionError("the generated module calls mathfn other than through bindings")
    return result


def vendored_source(names: list[str]) -> str:
    """The source of `mathfn`'s `names` and everything they use, prefixed, without docstrings."""
    tree = ast.parse(inspect.getsource(mathfn))
    top: dict[str, ast.stmt] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            top[node.name] = node
        elif isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(
                node.targets[0], ast.Name):
            top[node.targets[0].id] = node
    needed: list[str] = []
    pending = list(names)
    while pending:
        name = pending.pop()
        if name in needed:
            continue
        needed.append(name)
        pending += [n.id for n in ast.walk(top[name]) if isinstance(n, ast.Name) and n.id in top
                    and n.id not in needed]
    renamer = _Prefix(set(top))
    constants: list[str] = []
    functions: list[str] = []
    for name, node in top.items():  # mathfn's order: constants before their users
        if name in needed:
            copy = renamer.visit(ast.parse(ast.unparse(node)).body[0])
            if isinstance(copy, ast.FunctionDef) and _docstring(copy):
                copy.body = copy.body[1:]
            (functions if isinstance(copy, ast.FunctionDef) else constants).append(
                ast.unparse(copy))
    return "\n".join(constants) + "\n\n\n" + "\n\n\n".join(functions) + "\n\n"


def _docstring(node: ast.FunctionDef) -> bool:
    first = node.body[0]
    return isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(
        first.value.value, str) and len(node.body) > 1


class _Prefix(ast.NodeTransformer):
    """Prefix the names of mathfn's top level where they are defined and used.

    `math` becomes the generated module's `_math`.
    """

    def __init__(self, names: set[str]) -> None:
        self.names = names

    def visit_Name(self, node: ast.Name) -> ast.Name:
        if node.id in self.names:
            node.id = PREFIX + node.id
        elif node.id == "math":
            node.id = "_math"
        return node

    def visit_FunctionDef(self, node: ast.FunctionDef) -> ast.FunctionDef:
        if node.name in self.names:
            node.name = PREFIX + node.name
        self.generic_visit(node)
        return node
