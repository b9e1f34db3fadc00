"""Where a group file was included from, added to every diagnostic inside it.

A compiler says `included from network.yaml:14`; so does the designer, for each level of
nesting, so an error in a group file leads back to the network that uses it.

>>> from ib2c.designer.diagnostics import Diagnostic, Severity
>>> d = Diagnostic("E206", Severity.ERROR, "groups/safety.yaml", 7, 12, "unknown name `dd`")
>>> included = {"groups/safety.yaml": ("net.yaml", 14, 11)}
>>> with_inclusion([d], included)[0].related
(('net.yaml', 14, 11, 'included from here'),)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

from ib2c.designer.diagnostics import Diagnostic

Inclusion = tuple[str, int, int]  # the including file, line and column of its `group:`


def with_inclusion(diagnostics: Sequence[Diagnostic],
                   included: Mapping[str, Inclusion]) -> list[Diagnostic]:
    """The diagnostics, each in an included file with its chain of inclusions as notes."""
    out = []
    for d in diagnostics:
        notes: list[tuple[str, int, int, str]] = []
        file = d.file
        while file in included and len(notes) <= len(included):  # bounded: no cycle loops
            parent, line, column = included[file]
            notes.append((parent, line, column, "included from here"))
            file = parent
        out.append(dataclasses.replace(d, related=d.related + tuple(notes)) if notes else d)
    return out
