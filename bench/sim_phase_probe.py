"""Run `ib2c ARGS` with the CPU time of every process stamped where the phases of `ib2c sim` begin
and end; the stamps go to `$IB2C_PHASES/PID.txt` (one file per process).

Run by path, not as a module, so that `ib2c` comes from `PYTHONPATH` (another revision's
package, `bench.bench_sim.baseline_package`). Functions are wrapped by name where the code
has them, so the same probe times the code before and after the trace files and plots moved
into children that follow the run: the check, the controller, the loop, `write_run`, the
pickled result the plotting child reads, each plot, the writing child.
"""

from __future__ import annotations

import atexit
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


def main() -> int:
    """Wrap the phases, then run the command line."""
    _stamp("start")
    import ib2c.cli.main as cli
    import ib2c.cli.sim_command as sim
    import ib2c.runtime.background_plots as plots_child
    import ib2c.runtime.controllers as controllers
    import ib2c.runtime.mcap_trace as mcap_trace
    import ib2c.runtime.plot_behaviours as behaviours
    import ib2c.runtime.plots as plots
    import ib2c.runtime.simulation as simulation

    _wrap(sim, "load_checked", "check")
    _wrap(controllers, "make_controller", "controller")
    _wrap(simulation.Simulation, "run", "loop")
    _wrap(mcap_trace, "write_run", "write_run")
    _wrap(plots_child.BackgroundPlots, "draw", "send to plots")
    _wrap(pickle, "load", "unpickle")
    _wrap(plots, "plot_trajectory", "trajectory.png")
    _wrap(plots, "plot_behaviours", "behaviours.png", dump=True)
    # how the plotting child draws it now, in two processes (the lower half's is not stamped)
    _wrap(behaviours, "plot_behaviours_in_two", "behaviours.png", dump=True)
    _wrap(plots_child, "_draw", "plots", dump=True)
    _wrap(plots_child, "_draw_in_two", "plots", dump=True)
    try:
        import ib2c.runtime.background_writer as writer
    except ImportError:  # before the writing child
        pass
    else:
        _wrap(writer, "write_following", "writer", dump=True)
    atexit.register(_dump)
    return cli.main(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
