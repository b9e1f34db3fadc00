r"""Sweep files: many simulation runs of one network over worlds, seeds and param values.

A sweep file is YAML validated like a network file (`ib2c schema --kind sweep`); paths are
relative to the sweep file's folder::

    ib2c: 1                                   # optional format version
    sweep: flagship_tour
    network: ../05_flagship_explorer/network.yaml
    robot: ../robots/diff_explorer.yaml       # optional: default the network's `robot:`
    worlds: [../worlds/two_rooms.yaml, ../worlds/two_rooms_pillars.yaml]
    backend: pymunk                           # or pybullet
    controller: interpreter                   # or python, cpp (no monitors watched)
    seconds: 60                               # simulated time per run [s]
    stop: {goals: true, collisions: 5}        # end a run early: every goal, > 5 collisions
                                              # (output: explored — once it reads >= 0.5)
    seeds: 0..9                               # inclusive, or a list [1, 5, 7]
    params:                                   # by qualified name, within the declared range
      v_max: 0.2:0.5:4                        # a grid lo:hi:n (n values, ends included)
      stop.d_stop: [0.10, 0.12]               # or a list
    start: random                             # world (its `start`) or random (free, per seed)

The runs are every world × every combination of param values × every seed, in that order
(`ib2c.runtime.sweep_plan`). A grid's values are rounded to 12 significant digits, so the
table and the replay commands show `0.3`, not `0.30000000000000004`.

>>> from ib2c.designer.yaml_source import parse_text
>>> spec = validate(parse_text("sweep: s\nnetwork: n.yaml\nworlds: [w.yaml]\nseconds: 5\n"
...                            "seeds: 3..5\nparams: {v: '0.1:0.3:3', k: [1, 2]}\n", "s.yaml"))
>>> spec.seeds, spec.params
((3, 4, 5), {'v': (0.1, 0.2, 0.3), 'k': (1.0, 2.0)})
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, WithJsonSchema

from ib2c.designer.diagnostics import Diagnostic, DiagnosticError
from ib2c.designer.missing_files import missing_file_hint
from ib2c.designer.model_base import Identifier, Strict
from ib2c.designer.model_validation import locate, validate_mapping
from ib2c.designer.quantities import MAX_COUNT
from ib2c.designer.yaml_source import YamlDocument, YNode, read_file

MAX_RUNS = 100_000
MAX_SEED = 2**63 - 1
GRID_DIGITS = 12
SEED_RANGE = re.compile(r"^\s*(\d{1,19})\s*\.\.\s*(\d{1,19})\s*$")
GRID = re.compile(r"^\s*([^:]+):([^:]+):\s*(\d{1,6})\s*$")


def _seeds(value: Any) -> Any:
    """`A..B` (both included) or a list of whole numbers, as a tuple."""
    if isinstance(value, str):
        match = SEED_RANGE.match(value)
        if match is None:
            raise ValueError(f"`{value[:60]}` is not `FIRST..LAST` (say `0..99`) or a list")
        first, last = int(match[1]), int(match[2])
        if last < first:
            raise ValueError(f"`{value}`: the last seed is below the first")
        if last > MAX_SEED:
            raise ValueError(f"`{value}`: a seed lies in [0, 2**63)")
        if last - first >= MAX_RUNS:
            raise ValueError(f"`{value}` is more than {MAX_RUNS} seeds")
        return tuple(range(first, last + 1))
    if isinstance(value, list | tuple):
        if not value:
            raise ValueError("the list of seeds is empty")
        if not all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= MAX_SEED
                   for v in value):
            raise ValueError("every seed is a whole number in [0, 2**63)")
        if len(set(value)) != len(value):
            raise ValueError("a seed is listed twice")
        return tuple(value)
    raise ValueError("write `FIRST..LAST` (say `0..99`) or a list of whole numbers")


def _rounded(value: float) -> float:
    return float(f"{value:.{GRID_DIGITS}g}")


def _values(value: Any) -> Any:
    """A grid `lo:hi:n` (n evenly spaced values, ends included) or a list of numbers."""
    if isinstance(value, str):
        match = GRID.match(value)
        if match is None:
            raise ValueError(f"`{value[:60]}` is not a grid `LO:HI:N` (say `0.2:0.5:4`) or a "
                             "list of numbers")
        try:
            low, high = float(match[1]), float(match[2])
        except ValueError:
            raise ValueError(f"`{value[:60]}`: LO and HI are numbers") from None
        count = int(match[3])
        if not (math.isfinite(low) and math.isfinite(high)) or high < low:
            raise ValueError(f"`{value}`: LO and HI are finite and LO ≤ HI")
        if count < 1 or (count == 1 and high != low):
            raise ValueError(f"`{value}`: N is at least 2 (1 only when LO = HI)")
        step = (high - low) / (count - 1) if count > 1 else 0.0
        return tuple(_rounded(low + k * step) if k < count - 1 else high for k in range(count))
    if isinstance(value, list | tuple):
        if not value:
            raise ValueError("the list of values is empty")
        if not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
                   for v in value):
            raise ValueError("every value is a finite number")
        return tuple(float(v) for v in value)
    raise ValueError("write a grid `LO:HI:N` (say `0.2:0.5:4`) or a list of numbers")


Seeds = Annotated[tuple[int, ...], BeforeValidator(_seeds), WithJsonSchema({
    "oneOf": [{"type": "string", "pattern": r"^\s*\d+\s*\.\.\s*\d+\s*$"},
              {"type": "array", "items": {"type": "integer", "minimum": 0}, "minItems": 1}],
    "description": "FIRST..LAST (both included) or a list of seeds"})]
Values = Annotated[tuple[float, ...], BeforeValidator(_values), WithJsonSchema({
    "oneOf": [{"type": "string", "pattern": r"^[^:]+:[^:]+:\s*\d+\s*$"},
              {"type": "array", "items": {"type": "number"}, "minItems": 1}],
    "description": "a grid LO:HI:N or a list of values"})]
ParamKey = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_.\[\]]*$", max_length=256)]


class StopSpec(Strict):
    """When a run ends before its `seconds`.

    Every goal reached, more than N collisions, or a network output at 0.5 or more (the
    mission's own end, `explored` of an explorer).
    """

    goals: bool = True
    collisions: Annotated[int, Field(ge=0, le=MAX_COUNT)] | None = None
    output: Identifier | None = None


class SweepSpec(Strict):
    """A sweep file.

    Attributes:
        base: the folder the file was read from (its paths are relative to it).
    """

    ib2c: Literal[1] = 1
    sweep: Identifier
    doc: str = ""
    network: str
    robot: str | None = None
    worlds: Annotated[list[str], Field(min_length=1, max_length=1000)]
    backend: Literal["pymunk", "pybullet"] = "pymunk"
    controller: Literal["interpreter", "python", "cpp"] = "interpreter"
    seconds: Annotated[float, Field(gt=0.0, le=86_400.0)]
    stop: StopSpec = StopSpec()
    seeds: Seeds = (0,)
    params: dict[ParamKey, Values] = {}
    start: Literal["world", "random"] = "world"
    base: str = Field(default=".", exclude=True)

    def path(self, name: str) -> str:
        """A path of the file, relative to the sweep file's folder (an absolute one as is)."""
        return str(Path(self.base) / name) if not Path(name).is_absolute() else name


def validate(document: YamlDocument, base: str = ".") -> SweepSpec:
    """Validate a parsed sweep document; `base` is the folder its paths are relative to.

    Raises:
        DiagnosticError: with every problem, positioned.
    """
    spec = validate_mapping(document, SweepSpec, "`sweep:`, `network:`, …")
    root = document.root
    runs = len(spec.worlds) * len(spec.seeds) * math.prod(len(v) for v in spec.params.values())
    if runs > MAX_RUNS:
        raise DiagnosticError([root.position.diagnostic(
            "E106", f"the sweep has {runs} runs; at most {MAX_RUNS} are allowed",
            hint="fewer seeds or coarser grids")])
    return spec.model_copy(update={"base": base})


def missing_files(spec: SweepSpec, root: YNode) -> list[Diagnostic]:
    """An E100 at every `network:`, `robot:` or world the sweep names that does not exist."""
    named: list[tuple[tuple[str, ...] | tuple[str, int], str, str]] = [
        (("network",), "network", spec.network)]
    named += [(("robot",), "robot", spec.robot)] if spec.robot else []
    named += [(("worlds", k), "world", world) for k, world in enumerate(spec.worlds)]
    problems = []
    for where, kind, written in named:
        path = Path(spec.path(written))
        if not path.is_file():
            problems.append(locate(root, where).diagnostic(
                "E100", f"{kind} file `{written}` not found (looked for {path})",
                hint=missing_file_hint(path, written, "the sweep file")))
    return problems


def load_sweep(path: Path | str) -> tuple[SweepSpec, YamlDocument]:
    """Read and validate the sweep file at `path`.

    Raises:
        DiagnosticError: on an unreadable file or any validation problem.
    """
    path = Path(path)
    document = read_file(path, str(path))
    return validate(document, str(path.parent)), document
