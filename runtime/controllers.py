"""Which controller runs a network in the simulation loop, and making it.

Three controllers give the same trace (`ib2c sim --controller`):

- `interpreter` — the reference interpreter (`ib2c.designer.execution.interpreter`), the only
  one with run-time monitors (spec §7);
- `python` — the generated Python controller (`ib2c.runtime.generated_controller`);
- `cpp` — the generated C++ controller compiled once into a cache folder and called through
  its C ABI (`ib2c.runtime.compiled_controller`), the fastest.

The default (`make_controller(None, …)`) depends only on the network, the options and the machine,
never on what the cache holds, so the same files and seed give the same bytes run after run:
the interpreter when monitor violations are asked for (`--violations`), else `cpp` when a C++
compiler is on PATH and the network has a C++ counterpart without maps or plans to show, else
`python`. The first run of a network with `cpp` compiles it (about 1.5–2 s for the flagship on
a 2-core machine), which costs more than the compiled controller saves on a run of less than
a few simulated minutes; every later run of the same network reuses the library.

The three give the same trace where the generated C++ computes what Python computes bit for
bit (the flagship and `examples/09_fastslam`, whose FastSLAM computes on lists in the C++
order: every file byte-identical). Where a skill's C++ sums in another order the default run
writes other last digits on a machine with a compiler than on one without.
"""

from __future__ import annotations

import sys
from typing import Any

from ib2c.designer.ir import NetworkIR

CONTROLLERS = ("interpreter", "python", "cpp")


def make_controller(kind: str | None, ir: NetworkIR, monitor: Any = None) -> tuple[str, Any]:
    """The controller `kind` of `ir`, ready for `ib2c.runtime.simulation.Simulation`.

    Args:
        kind: one of `CONTROLLERS`, or None for the default (module docstring).
        ir: the network.
        monitor: the interpreter's run-time monitor (`Monitor`); monitor violations asked for
            make the interpreter the default.

    Returns:
        The kind chosen and the controller.

    Raises:
        CompilerMissing: `cpp` without a compiler (and no cached library).
        NotCompilable: `cpp` for a network that cannot run compiled.
    """
    from ib2c.runtime.compiled_controller import (
        CompiledController,
        ControllerBuild,
        NotCompilable,
        compiler,
        map_skills,
    )

    build = None
    if kind is None:
        kind = "interpreter" if monitor is not None else "python"
        if monitor is None and compiler() is not None and not map_skills(ir):
            try:
                build = ControllerBuild(ir)
                kind = "cpp"
            except NotCompilable:  # a skill without a C++ counterpart
                pass
    if kind == "interpreter":
        from ib2c.designer.execution.interpreter import Interpreter

        return kind, Interpreter(ir, monitor)
    if kind == "python":
        from ib2c.runtime.generated_controller import GeneratedController

        return kind, GeneratedController(ir)
    if kind == "cpp":
        build = build or ControllerBuild(ir)
        if not build.built() and build.compiler is not None:
            print(f"ib2c: compiling the C++ controller of `{ir.name}` once into {build.folder}",
                  file=sys.stderr)
        return kind, CompiledController(ir, build)
    raise ValueError(f"unknown controller {kind!r}; choose from {', '.join(CONTROLLERS)}")
