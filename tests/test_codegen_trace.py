"""Generated code names where each behaviour is written and keeps within 100 columns.

Every block of the generated C++ and Python opens with the node's name, its YAML file:line
and, for an expression behaviour, each expression as written; hostile text in those notes
stays inside its comment; no line of any generated file of any example (C++, Python,
vectorised Python; the copied headers too; the READMEs are prose and left out) passes
100 columns.
"""

from __future__ import annotations

import dataclasses
import io
import shutil
import subprocess
import tokenize
from pathlib import Path

import pytest

from ib2c.codegen.line_wrap import LIMIT
from ib2c.codegen.source_notes import source_notes
from ib2c.codegen.writer import render
from ib2c.designer.ir import ExpressionBehaviour, ExprField
from tests.test_codegen_embedded import EXAMPLES
from tests.test_codegen_support import ROOT, load_ir

VARIANTS = {"cpp": ("cpp", {}), "python": ("python", {}),
            "vectorised": ("python", {"vectorise": True})}


def _expressions(node: ExpressionBehaviour) -> list[tuple[str, ExprField]]:
    return ([*node.outputs, ("rating", node.rating), ("activity", node.activity),
             *node.derived] + [(f"{s.name} next", s.next) for s in node.state])


def _block_notes(text: str, marker: str, name: str, ends: tuple[str, ...]) -> list[str]:
    """The comment lines after the block comment of `name`, up to the block's code."""
    lines = [line.strip() for line in text.splitlines()]
    start = next(k for k, line in enumerate(lines) if line.startswith(f"{marker} {name}: "))
    notes = []
    for line in lines[start + 1:]:
        if not line.startswith(marker) or line.startswith(ends):
            break
        notes.append(line[len(marker):].strip())
    return notes


@pytest.mark.parametrize("language", ["cpp", "python"])
@pytest.mark.parametrize("example", EXAMPLES)
def test_every_behaviour_block_names_its_yaml_line_and_expressions(example, language):
    ir = load_ir(ROOT / "examples" / example / "network.yaml")
    files = render(ir, language)
    code = "\n".join(text for name, text in files.items()
                     if name.endswith((".py", ".cpp")) and "_part" in name or name.endswith(".py"))
    marker = "//" if language == "cpp" else "#"
    for node in ir.behaviours:
        notes = _block_notes(code, marker, node.name, ())
        assert notes[0] == f"{Path(node.pos.file).name}:{node.pos.line}", (node.name, notes)
        if isinstance(node, ExpressionBehaviour):
            joined = " ".join(" ".join(notes[1:]).split())
            for label, field in _expressions(node):
                assert f"{label} = {' '.join(field.text.split())}" in joined, (node.name, label)


@pytest.mark.parametrize("variant", sorted(VARIANTS))
@pytest.mark.parametrize("example", EXAMPLES)
def test_no_generated_line_passes_100_columns(example, variant):
    language, options = VARIANTS[variant]
    ir = load_ir(ROOT / "examples" / example / "network.yaml")
    long = [(name, number, len(line))
            for name, text in render(ir, language, **options).items() if not name.endswith(".md")
            for number, line in enumerate(text.splitlines(), 1) if len(line) > LIMIT]
    assert long == []


HOSTILE = ["a */ b /* c", "trailing backslash \\", "two\nlines\r\nand\rreturns",
           "trigraph ??/", "unicode \u00fc \U0001d11e \u2028 \u0085 \ufeff", "#error out",
           "x" * 300 + " " + "y " * 80]


def _hostile_node():
    ir = load_ir(ROOT / "examples" / "01_turn_and_stop" / "network.yaml")
    node = next(n for n in ir.behaviours if isinstance(n, ExpressionBehaviour))
    text = "\n".join(HOSTILE)
    return dataclasses.replace(node, rating=dataclasses.replace(node.rating, text=text),
                               pos=dataclasses.replace(node.pos, file="/x/*/ \\\n.yaml"))


def test_hostile_note_text_stays_in_a_python_comment():
    notes = source_notes(_hostile_node(), LIMIT - 2)
    source = "x = 1\n" + "".join(f"# {line}\n" for line in notes) + "y = 2\n"
    kinds = {token.type for token in tokenize.generate_tokens(io.StringIO(source).readline)}
    assert kinds <= {tokenize.NAME, tokenize.OP, tokenize.NUMBER, tokenize.NEWLINE,
                     tokenize.COMMENT, tokenize.NL, tokenize.ENDMARKER}
    names = [token.string for token in tokenize.generate_tokens(io.StringIO(source).readline)
             if token.type == tokenize.NAME]
    assert names == ["x", "y"]
    assert all(len(line) <= LIMIT - 2 for line in notes)


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ not installed")
def test_hostile_note_text_stays_in_a_cpp_comment(tmp_path):
    notes = source_notes(_hostile_node(), LIMIT - 3)
    # a note that continued its comment would hide `y` (-Wall -Werror: "multi-line comment")
    # or put code outside it (-trigraphs: ??/ is a backslash in C++14)
    source = ("int x = 1;\n" + "".join(f"// {line}\n" for line in notes)
              + "int y = 2;\nstatic_assert(sizeof(y) == sizeof(x), \"\");\n"
              + "int main() { return x + y == 3 ? 0 : 1; }\n")
    path = tmp_path / "notes.cpp"
    path.write_text(source, encoding="utf-8")
    result = subprocess.run(["g++", "-std=c++14", "-trigraphs", "-Wall", "-Werror", "-c",
                             str(path), "-o", str(tmp_path / "notes.o")],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert all(line.isascii() and not line.endswith("\\") for line in notes)
