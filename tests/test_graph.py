"""`ib2c graph`: DOT text with typed edge styles, clusters, a legend; SVG through Graphviz."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ib2c.cli.main import main
from ib2c.designer.check import check_network
from ib2c.designer.graph import EDGE_STYLES, to_dot

FIXTURES = Path(__file__).parent / "fixtures"


def test_edges_styled_by_kind_and_legend() -> None:
    text = to_dot(check_network(FIXTURES / "turn_and_stop.yaml").ir)
    assert f'"stop" -> "cruise" [{EDGE_STYLES["inhibition"]},' in text
    assert f'"input:go" -> "turn_to_target" [{EDGE_STYLES["stimulation"]},' in text
    assert f'"stop" -> "fuse_v" [{EDGE_STYLES["transfer"]},' in text
    assert "  legend [" in text and "shape=hexagon" in text


def test_groups_are_clusters_or_collapsed() -> None:
    ir = check_network(FIXTURES / "grouped_drive.yaml").ir
    assert 'subgraph "cluster_safety"' in to_dot(ir)
    collapsed = to_dot(ir, collapse_groups=True)
    assert "cluster_safety" not in collapsed and '"safety.halt"' not in collapsed
    assert '"safety" -> "cruise"' in collapsed


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz is not installed")
def test_svg_is_written(tmp_path: Path) -> None:
    out = tmp_path / "g.svg"
    assert main(["graph", str(FIXTURES / "grouped_drive.yaml"), "-o", str(out), "--data"]) == 0
    assert out.read_text().lstrip().startswith("<?xml") and "safety" in out.read_text()


def test_dot_needs_no_graphviz(tmp_path: Path) -> None:
    out = tmp_path / "g.dot"
    assert main(["graph", str(FIXTURES / "turn_and_stop.yaml"), "-o", str(out)]) == 0
    assert out.read_text().startswith('digraph "turn_and_stop"')
    assert main(["graph", str(FIXTURES / "turn_and_stop.yaml"), "-o",
                 str(tmp_path / "g.jpg2")]) == 2
