"""`ib2c check` on a robot, world or sweep file: the same validation its command would do.

A user who writes a world file checks it the way they check a network, before the run that
reads it. The file tells its kind by its top-level key (`robot: NAME`, `world: NAME`,
`sweep: NAME`, `designer/file_kinds.py`); a network file is none of these and goes the
network's way. A sweep is checked as `ib2c sweep` loads it: the file, its network (whose own
diagnostics come along), its params against the network's, and every world it names.
"""

from __future__ import annotations

from pathlib import Path

from ib2c.designer.check import CheckResult, check_network
from ib2c.designer.diagnostics import Diagnostic, DiagnosticError
from ib2c.designer.file_kinds import KINDS, names_kind
from ib2c.designer.yaml_source import YMap

DESCRIPTION_KINDS = tuple(kind for kind in KINDS if kind != "network")


def description_kind(result: CheckResult, path: str) -> str | None:
    """`robot`, `world` or `sweep` when the file checked as a network names itself one.

    Read from the document the network's check parsed (it refused the file as a network), so
    a network file is parsed once; a file that did not parse is None: its error stands.
    """
    document = result.documents.get(path)
    if result.ir is not None or document is None or not isinstance(document.root, YMap):
        return None
    return next((kind for kind in DESCRIPTION_KINDS if names_kind(document.root, kind)), None)


def check_description(path: str, kind: str, allow_outside: bool = False) -> CheckResult:
    """Validate the `kind` file at `path`; its diagnostics (and those of what it names)."""
    if kind == "robot":
        return CheckResult(None, _problems(_load_robot, path), {})
    if kind == "world":
        return CheckResult(None, _problems(_load_world, path, allow_outside), {})
    return _check_sweep(path)


def _load_robot(path: str) -> None:
    from ib2c.designer.robot_description import load_robot

    load_robot(path)


def _load_world(path: str, allow_outside: bool) -> None:
    from ib2c.runtime.world_description import load_world

    load_world(path, allow_outside=allow_outside)


def _problems(load, *arguments) -> list[Diagnostic]:
    """The diagnostics `load(*arguments)` raises, none when it loads."""
    try:
        load(*arguments)
    except DiagnosticError as error:
        return list(error.diagnostics)
    return []


def _check_sweep(path: str) -> CheckResult:
    """The sweep file's diagnostics, then its network's, its params' and its worlds'."""
    from ib2c.designer.yaml_source import read_file
    from ib2c.runtime.sweep_description import missing_files, validate
    from ib2c.runtime.sweep_plan import param_diagnostics

    try:
        document = read_file(Path(path), path)
    except DiagnosticError as error:
        return CheckResult(None, list(error.diagnostics), {})
    try:
        spec = validate(document, str(Path(path).parent))
    except DiagnosticError as error:  # shown with the sweep file's lines
        return CheckResult(None, list(error.diagnostics), {path: document})
    missing = missing_files(spec, document.root)
    if missing:
        return CheckResult(None, missing, {path: document})
    robot = spec.path(spec.robot) if spec.robot else None
    network = check_network(spec.path(spec.network), robot=robot)
    diagnostics = list(network.diagnostics)
    if network.ir is not None and not network.errors:
        diagnostics += param_diagnostics(spec, document, network.ir)
    for world in spec.worlds:
        diagnostics += _problems(_load_world, str(spec.path(world)), False)
    documents = {path: document, **network.documents}
    return CheckResult(network.ir, diagnostics, documents)
