"""The live monitor page in a real browser: Playwright driving Debian's Chromium.

The browser is `IB2C_CHROMIUM` or the `chromium` on the PATH (`make setup` installs Debian's
package); no browser is downloaded. Every wait is on a condition of the page or of the run,
never a sleep. Expected values come from the run itself (its trace rows, kept at full rate)
or from an undisturbed run of the same files and seed, never from the frames the page got.
Screenshots go to the test's output folder.
"""

from __future__ import annotations

import csv
import os
import shutil
import threading

import pytest

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.monitor_description import network_description, world_description
from ib2c.runtime.monitor_server import MonitorServer
from ib2c.runtime.monitor_session import MonitorSession
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import load_world

sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")

FLAGSHIP = ("examples/05_flagship_explorer/network.yaml", "examples/robots/diff_explorer.yaml",
            "examples/worlds/two_rooms.yaml")
TUNABLE = ("tests/networks/monitor/tunable_cruise.yaml", "examples/01_turn_and_stop/robot.yaml",
           "examples/worlds/corridor.yaml")
TIMEOUT = 20_000  # [ms] for any one condition


def chromium() -> str | None:
    """The Chromium binary to drive: `IB2C_CHROMIUM`, else Debian's `chromium`."""
    return os.environ.get("IB2C_CHROMIUM") or shutil.which("chromium")


@pytest.fixture(scope="module")
def browser():
    path = chromium()
    if path is None:
        pytest.skip("no Chromium: install Debian's `chromium` (make setup) or set IB2C_CHROMIUM")
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=path, headless=True,
                                              args=["--no-sandbox"])
        yield launched
        launched.close()


class LiveRun:
    """A simulation served to the page, paused after its first cycle, in a thread."""

    def __init__(self, files, seconds):
        network, robot, world = files
        self.ir = build(network).ir
        self.controller = Interpreter(self.ir)
        world_spec = load_world(world)
        self.backend = make_backend("pymunk", load_robot(robot), world_spec, self.ir.dt)
        self.session = MonitorSession(self.ir, self.controller, paused=True)
        self.server = MonitorServer(self.session, network_description(
            self.ir, world_description(world_spec)))
        self.session.publish = self.server.publish
        self.url = self.server.start()
        self.simulation = Simulation(self.controller, self.backend,
                                     trace_columns=self.ir.trace_columns(), network=self.ir.name)
        self.result = None
        self.thread = threading.Thread(target=self._run, args=(seconds,), daemon=True)
        self.thread.start()

    def _run(self, seconds):
        self.result = self.simulation.run(seconds, on_cycle=self.session)
        self.session.finish()

    def column(self, name):
        return self.ir.trace_columns()[1:].index(name)

    def finish(self):
        self.session.close()
        self.thread.join(60)
        self.backend.close()
        self.server.stop()


def reference(files, seconds):
    """The same run without the monitor."""
    network, robot, world = files
    ir = build(network).ir
    backend = make_backend("pymunk", load_robot(robot), load_world(world), ir.dt)
    try:
        return Simulation(Interpreter(ir), backend, trace_columns=ir.trace_columns(),
                          network=ir.name).run(seconds)
    finally:
        backend.close()


@pytest.fixture
def page(browser):
    opened = browser.new_page(viewport={"width": 1400, "height": 900})
    opened.set_default_timeout(TIMEOUT)
    yield opened
    opened.close()


def open_page(page, run):
    page.goto(run.url)
    page.wait_for_function("document.body.dataset.ready === 'true'")
    page.wait_for_function("document.querySelector('#state').dataset.paused === 'true'")


def shown_cycle(page):
    return int(page.get_attribute("#clock", "data-cycle"))


def bars(page, name):
    return [page.get_attribute(f"#bar-{name}-{meta}", "data-value")
            for meta in ("iota", "activity", "target_rating")]


def expected_bars(run, name, cycle):
    row = run.result.trace[cycle]
    return [repr(row[run.column(f"{name}.{meta}")]) for meta in
            ("iota", "activity", "target_rating")]


def test_bars_follow_the_trace_and_the_timeline_scrubs_back(browser, page, tmp_path):
    run = LiveRun(FLAGSHIP, 4.0)
    try:
        open_page(page, run)
        for _ in range(3):
            before = shown_cycle(page)
            page.click("#step")
            page.wait_for_function(f"Number(document.querySelector('#clock').dataset.cycle) "
                                   f"> {before}")
        assert shown_cycle(page) == 3
        page.click("#resume")
        run.thread.join(60)
        last = len(run.result.trace) - 1
        page.wait_for_function(f"document.querySelector('#clock').dataset.cycle === '{last}'")
        names = [b.name for b in run.ir.behaviours]
        for name in names:
            assert [float(v) for v in bars(page, name)] == \
                [float(v) for v in expected_bars(run, name, last)], name
        page.click("#node-approach_goal")
        page.wait_for_selector("#panel:not([hidden])")
        assert "network.yaml:" in page.inner_text("#panel-where")
        page.screenshot(path=str(tmp_path / "monitor_live.png"))
        # scrubbing: the timeline's k-th frame shows the values the run had in its cycle
        frames = run.session.frames()
        k = len(frames) // 2
        page.evaluate(f"(() => {{ const t = document.querySelector('#timeline'); t.value = "
                      f"'{k}'; t.dispatchEvent(new Event('input')); }})()")
        cycle = frames[k]["cycle"]
        page.wait_for_function(f"document.querySelector('#clock').dataset.cycle === '{cycle}'")
        for name in names:
            assert [float(v) for v in bars(page, name)] == \
                [float(v) for v in expected_bars(run, name, cycle)], name
        page.screenshot(path=str(tmp_path / "monitor_scrubbed.png"))
        # a page that joins late is sent the whole history
        late = browser.new_page()
        late.goto(run.url)
        late.wait_for_function(f"window.ib2c.frames.length === {len(frames)}")
        late.close()
    finally:
        run.finish()


def test_a_disabled_behaviour_goes_to_zero_and_the_path_changes(page, tmp_path):
    seconds = 4.0
    run = LiveRun(FLAGSHIP, seconds)
    try:
        open_page(page, run)
        page.click("#node-approach_goal")
        page.select_option("#panel-mode", "disabled")
        page.wait_for_function("window.ib2c.status.modes.approach_goal === 'disabled'")
        page.click("#resume")
        run.thread.join(60)
        last = len(run.result.trace) - 1
        page.wait_for_function(f"document.querySelector('#clock').dataset.cycle === '{last}'")
        assert float(page.get_attribute("#bar-approach_goal-activity", "data-value")) == 0.0
        activity = run.column("approach_goal.activity")
        assert all(row[activity] == 0.0 for row in run.result.trace[1:])
        undisturbed = reference(FLAGSHIP, seconds)
        assert max(row[activity] for row in undisturbed.trace) > 0.5
        moved = abs(run.result.trajectory[-1, :2] - undisturbed.trajectory[-1, :2]).max()
        assert moved > 0.1
        page.screenshot(path=str(tmp_path / "monitor_disabled.png"))
    finally:
        run.finish()


def test_a_tuned_param_reaches_the_controller_and_one_out_of_range_is_refused(page, tmp_path):
    run = LiveRun(TUNABLE, 2.0)
    try:
        open_page(page, run)
        slider = "#param-v_cruise"
        page.wait_for_selector(slider)
        page.evaluate("(() => { const s = document.querySelector('#param-v_cruise'); "
                      "s.value = '0.2'; s.dispatchEvent(new Event('change')); })()")
        page.wait_for_function("window.ib2c.status.params.v_cruise === 0.2")
        assert run.controller.params["v_cruise"] == 0.2
        page.evaluate("window.ib2c.socket.send(JSON.stringify({command: 'param', "
                      "key: 'v_cruise', value: 0.9}))")
        page.wait_for_function("document.querySelector('#message').textContent.includes("
                               "'outside its declared range')")
        page.click("#resume")
        run.thread.join(60)
        v, cruise = run.column("v"), run.column("cruise.activity")
        cruising = [row[v] for row in run.result.trace[1:] if row[cruise] == 1.0]
        assert cruising and all(value == 0.2 for value in cruising)
        assert run.result.trace[0][v] == 0.4  # the declared value, before the change
        page.screenshot(path=str(tmp_path / "monitor_tuned.png"))
    finally:
        run.finish()


def test_a_recorded_trace_replays_on_the_same_page(page, tmp_path):
    from ib2c.cli.main import main
    from ib2c.runtime.trace_replay import ReplaySession, load_replay

    network, _, world = FLAGSHIP
    assert main(["sim", network, "--world", world, "--seconds", "3", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    replay = load_replay(tmp_path / "trace.mcap")
    server = MonitorServer(ReplaySession(replay), network_description(
        replay.ir, replay.world, replay.reach, "replay"))
    try:
        page.goto(server.start())
        page.wait_for_function("document.body.dataset.ready === 'true'")
        page.wait_for_function(f"window.ib2c.frames.length === {len(replay.frames)}")
        assert not page.is_visible("#controls")
        with open(tmp_path / "trace.csv", encoding="utf-8") as stream:
            trace = list(csv.DictReader(stream))
        k = len(replay.frames) // 3
        page.evaluate(f"(() => {{ const t = document.querySelector('#timeline'); t.value = "
                      f"'{k}'; t.dispatchEvent(new Event('input')); }})()")
        cycle = replay.frames[k]["cycle"]
        page.wait_for_function(f"document.querySelector('#clock').dataset.cycle === '{cycle}'")
        for behaviour in replay.ir.behaviours:
            assert [float(v) for v in bars(page, behaviour.name)] == \
                [float(trace[cycle][f"{behaviour.name}.{meta}"])
                 for meta in ("iota", "activity", "target_rating")], behaviour.name
        page.evaluate("window.ib2c.socket.send(JSON.stringify({command: 'pause'}))")
        page.wait_for_function("document.querySelector('#message').textContent.includes("
                               "'takes no commands')")
        page.screenshot(path=str(tmp_path / "monitor_replay.png"))
    finally:
        server.stop()
