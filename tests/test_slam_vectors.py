"""The SLAM library reproduces the shared vectors of `tests/vectors/slam/`.

The vectors come from `tests/vectors/make_slam_vectors.py`, which computes every expected
value by another route than the library (see its docstring).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ib2c.library.slam.icp import rigid_alignment
from ib2c.library.slam.loop_closing import ScanGraph
from ib2c.library.slam.scan_correlation import correlate_scans
from ib2c.library.slam.uncertainty import covariance_ellipse, range_bearing_covariance
from tests.slam_scenes import room_scan

HERE = Path(__file__).parent / "vectors"


def load(name: str) -> list[dict]:
    return json.loads((HERE / "slam" / f"{name}.json").read_text(encoding="utf-8"))["cases"]


@pytest.mark.parametrize("script", ["make_slam_vectors.py", "make_slam_skill_vectors.py"])
def test_vectors_are_up_to_date(script):
    result = subprocess.run([sys.executable, str(HERE / script), "--check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("case", load("alignment"), ids=lambda c: c["name"])
def test_alignment_matches_horn(case):
    rotation, translation = rigid_alignment(case["model"], case["data"])
    assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-12)
    assert rotation == pytest.approx(np.array(case["rotation"]), abs=1e-9)
    assert translation == pytest.approx(np.array(case["translation"]), abs=1e-9)


def test_mirrored_sets_need_the_reflection_guard():
    # without the guard V Uᵀ is the reflection: det −1, not the rotation of the vectors
    for case in (c for c in load("alignment") if c["reflection"]):
        d, m = np.array(case["data"]), np.array(case["model"])
        u, _, vt = np.linalg.svd((d - d.mean(0)).T @ (m - m.mean(0)))
        assert np.linalg.det(vt.T @ u.T) == pytest.approx(-1.0)


@pytest.mark.parametrize("case", load("scan_correlation"), ids=lambda c: c["name"])
def test_scan_correlation_matches_the_vectors(case):
    r0, a0 = room_scan(case["start"])
    r1, a1 = room_scan(case["pose"])
    result = correlate_scans(r0, a0, r1, a1)
    assert (result.peak_lag, result.shift_x, result.shift_y) == (
        case["peak_lag"], case["shift_x"], case["shift_y"])
    assert result.rotation_lag == pytest.approx(case["rotation_lag"], abs=case["lag_tolerance"])


@pytest.mark.parametrize("case", load("uncertainty"), ids=lambda c: c["name"])
def test_uncertainty_matches_the_vectors(case):
    if "range" in case:
        covariance = range_bearing_covariance(case["range"], case["direction"],
                                              case["range_sigma"], case["bearing_sigma"])
        assert covariance == pytest.approx(np.array(case["covariance"]), abs=1e-12)
    major, minor, angle = covariance_ellipse(case["covariance"])
    assert (minor ** 2, major ** 2) == pytest.approx(tuple(case["eigenvalues"]), abs=1e-12)
    assert angle == pytest.approx(case["major_axis"], abs=1e-9)


def test_loop_candidates_match_the_vectors():
    (case,) = load("loop_candidates")
    graph = ScanGraph()
    for x, y in case["nodes"]:
        graph.add_node(np.zeros((0, 2)), pose=(x, y, 0.0))
    found = graph.loop_candidates(case["radius"], case["exclude_last"])
    assert [k for k, _ in found] == [k for k, _ in case["candidates"]]
    assert [d for _, d in found] == pytest.approx([d for _, d in case["candidates"]], abs=1e-12)
    assert [round(d, 4) for _, d in found] == [0.3606, 0.7280]  # the catalogue's figures
    assert math.isclose(found[0][1], math.hypot(0.3, 0.2))
