"""`ib2c sim --monitor` and `ib2c replay` as processes: the URL printed, the page served, Ctrl-C."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import urllib.request

FLAGSHIP = "examples/05_flagship_explorer/network.yaml"
WORLD = "examples/worlds/two_rooms.yaml"


def _sigint_by_default() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def serve(arguments):
    """Start `ib2c ARGUMENTS`; the process and the page's URL it printed first."""
    # Ctrl-C as from a terminal: a test run started in the background of a shell has SIGINT
    # ignored, which the command would inherit and keep (as every program does)
    process = subprocess.Popen([sys.executable, "-m", "ib2c", *arguments],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=_sigint_by_default)
    line = process.stdout.readline()
    assert line.startswith("monitor: http://127.0.0.1:"), line + process.stderr.read()
    return process, line.split()[1]


def stop(process):
    """Ctrl-C: the command ends the page and exits 0."""
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 0, err
    return out


def test_sim_serves_the_page_while_it_runs_and_after(tmp_path):
    process, url = serve(["sim", FLAGSHIP, "--world", WORLD, "--seconds", "2", "--no-plots",
                          "--monitor", "0", "-o", str(tmp_path)])
    try:
        for line in process.stdout:
            if "until Ctrl-C" in line:
                break
        with urllib.request.urlopen(url + "network", timeout=10) as response:
            description = json.load(response)
        assert description["network"] == "flagship_explorer" and description["mode"] == "live"
        assert "<svg" in description["svg"]
        with urllib.request.urlopen(url, timeout=10) as response:
            assert b"monitor.js" in response.read()
    finally:
        stop(process)
    assert (tmp_path / "trace.mcap").stat().st_size > 0


def test_replay_serves_a_recorded_trace(tmp_path):
    from ib2c.cli.main import main

    assert main(["sim", FLAGSHIP, "--world", WORLD, "--seconds", "1", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    process, url = serve(["replay", str(tmp_path / "trace.mcap"), "--monitor", "0"])
    try:
        # Ctrl-C before the command waits for it would interrupt the command instead.
        for line in process.stdout:
            if "until Ctrl-C" in line:
                break
        with urllib.request.urlopen(url + "network", timeout=10) as response:
            description = json.load(response)
        assert description["mode"] == "replay"
        assert len(description["world"]["goals"]) == 13
    finally:
        stop(process)


def test_replay_refuses_a_file_that_is_no_trace(tmp_path, capsys):
    from ib2c.cli.main import main

    (tmp_path / "x.mcap").write_bytes(b"not mcap")
    assert main(["replay", str(tmp_path / "x.mcap"), "--monitor", "0"]) == 2
    assert "not an MCAP trace" in capsys.readouterr().err
