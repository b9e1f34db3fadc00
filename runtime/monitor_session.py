"""The live monitor's side of the control loop: frames out at a display rate, commands in.

`MonitorSession` is the loop's `on_cycle` observer (`ib2c.runtime.simulation.Simulation.run`).
After every cycle it looks at the wall clock; once a display period (1/25 s by default) has
passed since the last frame it turns the cycle into a frame — cycle, time, pose, ι, a and r of
every behaviour, derived activities, outputs, the latest laser scan — keeps it in the history
(a page that joins late is sent the history, and the timeline scrubs through it) and hands it
to the publisher. The other cycles cost one clock read and a scan of the activities for
breakpoints, so a fast loop is not slowed by the page: the MCAP file still gets every cycle.

Commands come from the page's thread and are applied between two cycles, in the loop's thread:
pause, step (one cycle, then paused again) and resume; a behaviour's stimulation mode (`auto`,
`enabled`: s forced to 1, `disabled`: s forced to 0, finstruct's semantics); a param's value,
refused outside its declared range (the proofs hold only inside it) and for a param that
declares none; a breakpoint that pauses the loop in the cycle a behaviour becomes active
(a > 0 after a cycle with a = 0).
"""

from __future__ import annotations

import math
import queue
import threading
import time
from collections.abc import Callable
from typing import Any

from ib2c.designer.ir import NetworkIR
from ib2c.runtime.param_values import value_problem

DISPLAY_RATE = 25.0
"""Frames per second the page gets at most [Hz]."""

MAX_HISTORY = 200_000
"""Frames kept for the timeline (more than two hours at 25 Hz); older ones are dropped."""

STIMULATION_MODES = {"auto": None, "enabled": 1.0, "disabled": 0.0}
"""finstruct's stimulation modes and the stimulation s they force (None: the wired source)."""


class CommandRefused(ValueError):
    """A command the monitor does not carry out, with the reason."""


def _value(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


class MonitorSession:
    """Frames for the page and commands for the controller (see the module docstring).

    Args:
        ir: the network.
        controller: the running controller; stimulation modes and params need the interpreter
            (`force_stimulation`, `set_param`).
        publish: called with every frame (from the loop's thread).
        display_rate: frames per second at most [Hz].
        paused: start paused (the loop waits after its first cycle).
        pausable: whether the loop may wait at all; a robot on hardware may not (its link's
            watchdog would stop it), so pause, step and breakpoints are refused.
        clock: the wall clock [s].
    """

    def __init__(self, ir: NetworkIR, controller: Any,
                 publish: Callable[[dict], None] = lambda frame: None,
                 display_rate: float = DISPLAY_RATE, paused: bool = False,
                 pausable: bool = True, clock: Callable[[], float] = time.monotonic) -> None:
        self.ir = ir
        self.controller = controller
        self.publish = publish
        self.period = 1.0 / display_rate
        self.clock = clock
        self.commands: queue.Queue[dict] = queue.Queue()
        self.wake = threading.Event()
        self.pausable = pausable
        self.paused = paused and pausable
        self.steps = 0  # cycles to run before pausing again
        self.cycle = -1
        self.last_frame = -math.inf
        self.history: list[dict] = []
        self.lock = threading.Lock()  # guards history, modes, breakpoints, params
        self.modes = {b.name: "auto" for b in ir.behaviours}
        self.breakpoints: set[str] = set()
        self.stopped_at: str | None = None
        columns = ir.trace_columns()[1:]
        position = {c: k for k, c in enumerate(columns)}
        self.behaviours = [b.name for b in ir.behaviours]
        self.meta = [(position[f"{b}.iota"], position[f"{b}.activity"],
                      position[f"{b}.target_rating"]) for b in self.behaviours]
        self.derived = [[position[f"{b.name}.derived.{d}"] for d in b.derived_names]
                        for b in ir.behaviours]
        self.outputs = [(c, position[c]) for c in ir.output_columns()]
        self.active = [False] * len(self.behaviours)
        self.params = {p.key: p for p in ir.params}
        self.closed = False
        self.finished = False
        self.latest: Any = None
        self.latest_row: list[float] = []
        self.latest_pose: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self.latest_scan: tuple | None = None

    # --- the page's thread -------------------------------------------------------------

    def submit(self, command: dict) -> None:
        """Queue a command from the page; refused ones raise `CommandRefused` at once."""
        self._validate(command)
        self.commands.put(command)
        self.wake.set()

    def _validate(self, command: dict) -> None:
        kind = command.get("command")
        if kind in ("pause", "step", "breakpoint") and not self.pausable:
            raise CommandRefused(f"{kind}: a robot on hardware runs on; it is not paused")
        if kind in ("pause", "resume", "step"):
            return
        if kind == "stimulation":
            if command.get("behaviour") not in self.modes:
                raise CommandRefused(f"no behaviour `{command.get('behaviour')}`")
            if command.get("mode") not in STIMULATION_MODES:
                raise CommandRefused(f"stimulation mode `{command.get('mode')}` is none of "
                                     "auto, enabled, disabled")
            if not hasattr(self.controller, "force_stimulation"):
                raise CommandRefused("stimulation modes need the interpreter")
            return
        if kind == "breakpoint":
            if command.get("behaviour") not in self.modes:
                raise CommandRefused(f"no behaviour `{command.get('behaviour')}`")
            return
        if kind == "param":
            param = self.params.get(command.get("key", ""))
            if param is None:
                raise CommandRefused(f"no param `{command.get('key')}`")
            value = command.get("value")
            if not isinstance(value, int | float):
                raise CommandRefused(f"`{param.key}`: {value!r} is not a finite number")
            problem = value_problem(self.ir, param.key, float(value))
            if problem is not None:
                raise CommandRefused(problem)
            if not hasattr(self.controller, "set_param"):
                raise CommandRefused("tuning params needs the interpreter")
            return
        raise CommandRefused(f"unknown command `{kind}`")

    def frames(self) -> list[dict]:
        """A copy of the history, oldest first."""
        with self.lock:
            return list(self.history)

    def close(self) -> None:
        """Let a paused loop go on for good (the page is gone)."""
        self.closed = True
        self.paused = False
        self.wake.set()

    # --- the loop's thread -------------------------------------------------------------

    def __call__(self, result: Any) -> None:
        """After every cycle: breakpoints, a frame when one is due, commands, pausing."""
        self.cycle += 1
        row = result.trace[-1]
        hit = None
        for k, (_, activity, _) in enumerate(self.meta):
            active = row[activity] > 0.0
            if active and not self.active[k] and self.behaviours[k] in self.breakpoints:
                hit = self.behaviours[k]
            self.active[k] = active
        if hit is not None:
            self.paused, self.stopped_at = True, hit
        self.latest = result  # lists a live recorder may clear: the last cycle's row is kept
        self.latest_row, self.latest_pose = row, result.pose[-1]
        self.latest_scan = result.scans[-1] if result.scans else self.latest_scan
        now = self.clock()
        if now - self.last_frame >= self.period or self.paused or self.steps:
            self.last_frame = now
            self._frame()
        self._apply()
        while self.paused and not self.closed:
            self.wake.wait(0.1)
            self.wake.clear()  # a command queued meanwhile is still applied next
            self._apply()
        if self.steps:
            self.steps -= 1
            self.paused = self.steps == 0 and not self.closed

    def _apply(self) -> None:
        while True:
            try:
                command = self.commands.get_nowait()
            except queue.Empty:
                return
            with self.lock:
                self._carry_out(command)
            self.publish(self.status())

    def _carry_out(self, command: dict) -> None:
        kind = command["command"]
        if kind == "pause":
            self.paused = True
        elif kind == "resume":
            self.paused, self.stopped_at = False, None
        elif kind == "step":
            self.paused, self.steps = False, 1
        elif kind == "stimulation":
            self.modes[command["behaviour"]] = command["mode"]
            self.controller.force_stimulation(command["behaviour"],
                                              STIMULATION_MODES[command["mode"]])
        elif kind == "breakpoint":
            (self.breakpoints.add if command.get("on", True) else
             self.breakpoints.discard)(command["behaviour"])
        elif kind == "param":
            self.controller.set_param(command["key"], float(command["value"]))

    def status(self) -> dict:
        """What the controls show: paused, stimulation modes, breakpoints, param values."""
        with self.lock:  # the page's thread asks while the loop's changes them
            params = dict(getattr(self.controller, "params", {}))
            modes, breakpoints = dict(self.modes), sorted(self.breakpoints)
        return {"type": "status", "paused": self.paused, "cycle": self.cycle,
                "finished": self.finished, "pausable": self.pausable,
                "stopped_at": self.stopped_at, "modes": modes, "breakpoints": breakpoints,
                "params": {k: _value(v) for k, v in params.items()}}

    def finish(self) -> None:
        """After the last cycle: its frame, if the display rate skipped it, and the status."""
        if self.cycle >= 0 and (not self.history or self.history[-1]["cycle"] != self.cycle):
            self._frame()
        self.finished = True
        self.publish(self.status())

    def _frame(self) -> None:
        row = self.latest_row
        time_, x, y, heading = self.latest_pose
        frame = {"type": "frame", "cycle": self.cycle, "time": time_,
                 "pose": [x, y, heading],
                 "meta": [[_value(row[i]), _value(row[a]), _value(row[r])]
                          for i, a, r in self.meta],
                 "derived": [[_value(row[k]) for k in slots] for slots in self.derived],
                 "outputs": {name: _value(row[k]) for name, k in self.outputs},
                 "paused": self.paused}
        if self.latest_scan is not None:
            _, sensor, ranges = self.latest_scan
            first, last = self.latest.scan_angles.get(sensor, (-0.5 * math.pi, 0.5 * math.pi))
            frame["scan"] = {"sensor": sensor, "first": first, "last": last,
                             "ranges": [_value(r) for r in ranges]}
        with self.lock:
            self.history.append(frame)
            if len(self.history) > MAX_HISTORY:
                del self.history[: len(self.history) - MAX_HISTORY]
        self.publish(frame)
