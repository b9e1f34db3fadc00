"""What the fuzzer runs: one `ib2c` command line per target, in a prepared workspace.

A workspace is a folder whose `case/` subfolder is the working directory of every input: it
holds the input's files, the group files the fixtures use, a robot and a world to simulate in,
a small map image and the hostile neighbours an input may name (a fifo, a directory, a symlink
loop). The robot, world and trace targets run their input with BASE_NETWORK, a small clean network
with the inputs and outputs of `examples/01_turn_and_stop` (whose robot file binds them), so
only the fuzzed file can be wrong and the network's own check stays quick.
"""

from __future__ import annotations

import os
import shutil
import zlib
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
FIXTURES = ROOT / "tests" / "fixtures"

# Files the workspace provides, relative to `case/` (sources relative to the repository).
SUPPORT_FILES = {
    "groups/safety.yaml": "tests/fixtures/groups/safety.yaml",
    "robot.yaml": "examples/04_skills_wall_follower/robot.yaml",
    "../robots/diff_explorer.yaml": "examples/robots/diff_explorer.yaml",
    "base/robot.yaml": "examples/01_turn_and_stop/robot.yaml",
    "base/world.yaml": "examples/worlds/open_box.yaml",
}
BASE_NETWORK = """\
ib2c: 1
network: fuzz_base
dt: 0.05
inputs:
  bearing: {unit: rad, range: [-3.1416, 3.1416]}
  distance: {unit: m, range: [0, 4]}
  go: {kind: activity}
behaviours:
  drive:
    stimulation: go
    inputs: {beta: bearing, d: distance}
    outputs: {v: "0.2 * clamp(d, 0, 1)", rot: "clamp(beta, -1, 1)"}
    rating: 0
    activity: iota
outputs:
  v: {from: drive.v, unit: m/s}
  rot: {from: drive.rot}
"""
SIM_FLAGS = ("--seconds", "0.1", "--no-plots", "-o", "sim_out")
GENERATED = "generated"
"""Where the generate target writes (relative to `case/`); every Python file it holds must
compile, which `runner.invoke` checks after a successful run."""


@dataclass(frozen=True)
class Target:
    """One command under test.

    Attributes:
        name: the target's name.
        main_file: where the input's main file is written (relative to `case/`).
        command: argv of `ib2c` without the input's extra flags.
    """

    name: str
    main_file: str
    command: tuple[str, ...]

    def argv(self, flags: tuple[str, ...] = ()) -> list[str]:
        """The full argv for an input with extra `flags`."""
        return [*self.command, *flags]


TARGETS = {
    target.name: target
    for target in (
        Target("check", "network.yaml", ("check", "network.yaml")),
        Target("robot", "fuzz_robot.yaml",
               ("sim", "base/network.yaml", "--robot", "fuzz_robot.yaml", *SIM_FLAGS)),
        Target("world", "fuzz_world.yaml",
               ("sim", "base/network.yaml", "--robot", "base/robot.yaml", "--world",
                "fuzz_world.yaml", *SIM_FLAGS)),
        Target("trace", "fuzz_inputs.csv",
               ("trace", "base/network.yaml", "--inputs", "fuzz_inputs.csv", "-o", "trace.csv")),
        Target("generate", "network.yaml",
               ("generate", "network.yaml", "--lang", "python", "-o", GENERATED)),
    )
}


def png(width: int, height: int, pixels: bytes) -> bytes:
    """A greyscale PNG of `width` x `height` 8-bit pixels (row-major)."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return len(data).to_bytes(4, "big") + body + zlib.crc32(body).to_bytes(4, "big")

    rows = b"".join(b"\0" + pixels[r * width:(r + 1) * width] for r in range(height))
    header = width.to_bytes(4, "big") + height.to_bytes(4, "big") + bytes([8, 0, 0, 0, 0])
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows))
            + chunk(b"IEND", b""))


def prepare_workspace(root: Path) -> Path:
    """Lay out a workspace under `root`; return its `case/` folder (the working directory)."""
    case = root / "case"
    case.mkdir(parents=True, exist_ok=True)
    for relative, source in SUPPORT_FILES.items():
        target = case / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(ROOT / source, target)
    (case / "base" / "network.yaml").write_text(BASE_NETWORK, encoding="utf-8")
    (case / "map.png").write_bytes(png(8, 8, bytes(255 if (i // 8 + i % 8) % 3 else 0
                                                  for i in range(64))))
    (case / "folder").mkdir(exist_ok=True)
    if not (case / "fifo").exists():
        os.mkfifo(case / "fifo")
    if not (case / "loop").is_symlink():
        os.symlink("loop", case / "loop")
    return case


def warm_up(case_dir: Path) -> None:
    """Run every target once on its example files, quietly.

    Forked workers then inherit the imported modules and filled caches instead of each
    paying for them.
    """
    import contextlib
    import io

    from ib2c.cli.main import main

    samples = {"robot": "base/robot.yaml", "world": "base/world.yaml", "check": "robot.yaml",
               "generate": "robot.yaml"}
    previous = Path.cwd()
    os.chdir(case_dir)
    try:
        (case_dir / "fuzz_inputs.csv").write_text("bearing,distance,go\n0.1,1,1\n")
        for name, target in TARGETS.items():
            if name in samples:
                shutil.copyfile(samples[name], target.main_file)
            with contextlib.redirect_stdout(io.StringIO()), \
                    contextlib.redirect_stderr(io.StringIO()):
                main(target.argv())
            clean_case(case_dir, [case_dir / target.main_file])
    finally:
        os.chdir(previous)


def write_case(case_dir: Path, files: dict[str, bytes]) -> list[Path]:
    """Write an input's files into the workspace; return what to remove afterwards."""
    written = []
    for relative, content in files.items():
        path = case_dir / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(content)
        written.append(path)
    return written


def clean_case(case_dir: Path, written: list[Path]) -> None:
    """Remove an input's files and whatever its command wrote, restoring the workspace."""
    for path in written:
        path.unlink(missing_ok=True)
    for output in ("sim_out", "trace.csv", GENERATED):
        path = case_dir / output
        if path.is_dir():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
    for relative, source in SUPPORT_FILES.items():
        if relative in {str(p.relative_to(case_dir)) for p in written}:
            shutil.copyfile(ROOT / source, case_dir / relative)
