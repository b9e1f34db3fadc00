"""The ICP benchmark runs end to end and its three contenders find the same motion."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from bench.bench_icp import build_driver, ours_cpp, ours_python, reference_icp, scene
from tests.cpp_support import have_compiler

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_bench_icp_reports_a_row_per_size() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_icp", "--sizes", "300",
                             "--iterations", "5", "--repeats", "1"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = [line for line in result.stdout.splitlines() if line.lstrip().startswith("300 ")]
    assert len(rows) == 1
    fields = rows[0].replace("|", " ").replace("ms", " ").split()
    numbers = [float(f) for f in fields[1:]]
    assert all(value > 0 for value in numbers[:5]), rows[0]


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_contenders_agree_on_the_motion() -> None:
    model, data, truth = scene(400, seed=2)
    ours = ours_python(model, data, 15)
    reference = reference_icp(model, data, 15)
    assert ours == pytest.approx(reference, abs=1e-9)
    with tempfile.TemporaryDirectory() as folder:
        exe = build_driver(Path(folder))
        assert exe is not None
        _, cpp, done = ours_cpp(exe, model, data, 15, 1)
    assert done == 15 and cpp == pytest.approx(reference, abs=1e-9)
    assert ours == pytest.approx(truth, abs=0.01)
