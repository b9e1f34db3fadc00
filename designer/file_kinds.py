r"""Which of the description files a document is: network, robot, world or sweep.

Each kind names itself with its top-level key (`network: NAME`, `robot: NAME`,
`world: NAME`, `sweep: NAME`); a network's `robot:` and a sweep's `network:` are paths, not
names. A file of one kind handed where another belongs (a world file given as `--robot`)
would otherwise fail with one unknown-key error per line; it gets one error at the key that
tells what it is instead.

>>> from ib2c.designer.yaml_source import parse_text
>>> d = wrong_kind(parse_text("ib2c: 1\nworld: corridor\nwalls: []\n", "w.yaml"), "robot")
>>> d.code, d.line, d.message
('E103', 2, 'this is a world file, not a robot file')
>>> wrong_kind(parse_text("ib2c: 1\nrobot: r\n", "r.yaml"), "robot") is None
True
>>> wrong_kind(parse_text("ib2c: 1\nrobot: robots/r.yaml\n", "n.yaml"), "network") is None
True
>>> wrong_kind(parse_text("ib2c: 1\nsweep: s\nnetwork: n.yaml\n", "s.yaml"), "network").message
'this is a sweep file, not a network file'
"""

from __future__ import annotations

import re

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.model_base import IDENTIFIER
from ib2c.designer.yaml_source import YamlDocument, YMap

IDENTIFIER_TEXT = re.compile(IDENTIFIER)

KINDS = ("network", "robot", "world", "sweep")
_WHERE = {"network": "a network file goes to `ib2c check`, `generate` or `sim NET.yaml`",
          "robot": "a robot file goes to `--robot` or a network's `robot:`",
          "world": "a world file goes to `--world`",
          "sweep": "a sweep file goes to `ib2c sweep`"}


def wrong_kind(document: YamlDocument, expected: str) -> Diagnostic | None:
    """An E103 when `document` names itself another kind than `expected`, else None."""
    root = document.root
    if not isinstance(root, YMap) or names_kind(root, expected):
        return None
    found = next((kind for kind in KINDS if kind != expected and names_kind(root, kind)), None)
    if found is None:
        return None
    position = root.key_position(found) or root.position
    return position.diagnostic(
        "E103", f"this is a {found} file, not a {expected} file", hint=_WHERE[found])


def names_kind(root: YMap, kind: str) -> bool:
    """Whether `root` names itself a `kind` file: `kind: IDENTIFIER` at the top."""
    node = root.get(kind)
    value = getattr(node, "value", None)
    return isinstance(value, str) and IDENTIFIER_TEXT.fullmatch(value) is not None
