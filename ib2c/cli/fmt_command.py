"""Rewrite network files as plain YAML, expressions with commas in flow collections quoted.

`{v: clamp(x, -1, 1)}` becomes `{v: "clamp(x, -1, 1)"}`, which every YAML tool reads as the
designer does. Comments, key order and layout stay; a file that is plain YAML already is left
untouched. The rewritten text is parsed again and must give the same values. Exit code 0 done (with
`--check`: nothing to rewrite), 1 with `--check` when a file would change, 2 for a file that
cannot be read or parsed.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ib2c.cli.common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE, refuse_file
from ib2c.cli.console import report
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.plain_yaml import plain_text
from ib2c.designer.report import visible
from ib2c.designer.yaml_source import parse_text, read_file


def configure(parser) -> None:
    """Arguments of `ib2c fmt`."""
    parser.add_argument("files", nargs="+", metavar="FILE.yaml", help="files to rewrite in place")
    parser.add_argument("--check", action="store_true",
                        help="rewrite nothing; exit 1 when a file is not plain YAML")


def run(args) -> int:
    """Rewrite (or check) each file."""
    code = EXIT_OK
    for name in args.files:
        if refuse_file(name):
            code = max(code, EXIT_USAGE)
            continue
        try:
            document = read_file(Path(name), name)
        except DiagnosticError as error:
            first = error.diagnostics[0]
            print(visible(f"ib2c: {first.location}: {first.message}"), file=sys.stderr)
            code = max(code, EXIT_USAGE)
            continue
        if not document.rejoined:
            continue
        text = plain_text(document)
        rewritten = parse_text(text, name)
        assert not rewritten.rejoined and rewritten.root.plain() == document.root.plain()
        count = len(document.rejoined)
        if args.check:
            report(f"{name}: {count} expression{'s' if count != 1 else ''} to quote "
                   f"(ib2c fmt {name})")
            code = max(code, EXIT_ERRORS)
            continue
        try:
            Path(name).write_text(text, encoding="utf-8")
        except OSError as error:
            print(visible(f"ib2c: {name}: {error.strerror or error}"), file=sys.stderr)
            code = max(code, EXIT_USAGE)
            continue
        report(f"{name}: {count} expression{'s' if count != 1 else ''} quoted")
    return code
