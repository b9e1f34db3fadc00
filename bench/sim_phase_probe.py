"""Run `ib2c ARGS` with the CPU time of every process stamped where the phases of `ib2c sim` begin
and end; the stamps go to `$IB2C_PHASES/PID.txt` (one file per process).

Run by path, not as a module, so that `ib2c` comes from `PYTHONPATH` (another revision's
package, `bench.bench_sim.baseline_package`). Functions are wrapped by name where the code
has them, once their module is imported and in the process that imports it (no module is
imported for the probe's sake), so the same probe times the code before and after the trace
files and plots moved into children that follow the run: the check, the controller, the loop,
`write_run`, the pickled result the plotting child reads, each plot, the writing child.
"""

from __future__ import annotations

import atexit
import importlib.abc
import os
import pickle
import sys
import time
from collections.abc import Callable

_stamps: list[tuple[float, int, str]] = []


def _stamp(what: str) -> None:
    _stamps.append((time.process_time(), os.getpid(), what))


def _dump() -> None:
    with open(os.path.join(os.environ["IB2C_PHASES"], f"{os.getpid()}.txt"), "w",
              encoding="utf-8") as stream:
        stream.writelines(f"{cpu:.6f} {pid} {what}\n" for cpu, pid, what in _stamps)


def _wrap(owner: object, name: str, label: str, dump: bool = False) -> None:
    """Stamp `label >` and `label <` around `owner.name` when it has one."""
    original: Callable | None = getattr(owner, name, None)
    if original is None:
        return

    def wrapped(*args, **kwargs):
        _stamp(f"{label} >")
        try:
            return original(*args, **kwargs)
        finally:
            _stamp(f"{label} <")
            if dump:  # a child leaves by os._exit, without the exit hooks
                _dump()

    setattr(owner, name, wrapped)


# (module, function, label, dump): what is stamped, in whichever process imports the module.
_WRAPS = {
    "ib2c.cli.sim_command": [("load_checked", "check", False)],
    "ib2c.runtime.controllers": [("make_controller", "controller", False)],
    "ib2c.runtime.mcap_trace": [("write_run", "write_run", False)],
    "ib2c.runtime.background_plots": [("_draw", "plots", True),
                                      ("_draw_in_two", "plots", True)],
    "ib2c.runtime.plots": [("plot_trajectory", "trajectory.png", False),
                           ("plot_behaviours", "behaviours.png", True)],
    # how the plotting child draws it now, in two processes (the lower half's is not stamped)
    "ib2c.runtime.plot_behaviours": [("plot_behaviours_in_two", "behaviours.png", True)],
    "ib2c.runtime.background_writer": [("write_following", "writer", True)],
}


class _Stamping(importlib.abc.MetaPathFinder):
    """Wraps the functions of `_WRAPS` once their module has run, where it is imported.

    Importing the modules up front would import matplotlib and the MCAP writer into the
    parent, which `ib2c sim` leaves to its children, and time a start-up it does not have.
    """

    def find_spec(self, name, path, target=None):  # noqa: ANN001, ANN201 - the protocol's
        if name not in _WRAPS:
            return None
        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(name, path, target)
            if spec is not None and spec.loader is not None:
                loader = spec.loader
                run = loader.exec_module

                def exec_module(module, run=run, name=name):  # noqa: ANN001, ANN202
                    run(module)
                    for function, label, dump in _WRAPS[name]:
                        _wrap(module, function, label, dump)

                loader.exec_module = exec_module  # type: ignore[method-assign]
                return spec
        return None


def main() -> int:
    """Wrap the phases as their modules load, then run the command line."""
    _stamp("start")
    sys.meta_path.insert(0, _Stamping())
    import ib2c.cli.main as cli
    import ib2c.runtime.simulation as simulation

    _wrap(simulation.Simulation, "run", "loop")
    _wrap(pickle, "load", "unpickle")
    atexit.register(_dump)
    return cli.main(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
