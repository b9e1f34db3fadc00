"""`ib2c graph`'s layout, laid out by Graphviz (`dot -Tjson`) and measured.

Expectations come from the networks' YAML and IR (channels, inhibitions, source lines), not
from the drawing code: each DOF's levels are rows with inhibitions pointing up, channels meet
at one point of their fusion, inputs are on top and outputs at the bottom, every node's tooltip
is the line its YAML key is written on, and the legend lists exactly the marks drawn.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from ib2c.designer.check import check_network
from ib2c.designer.graph import to_dot
from ib2c.designer.ir import FusionBehaviour, ModuleIR, SignalKind

ROOT = Path(__file__).parent.parent
FLAGSHIP = ROOT / "examples/05_flagship_explorer/network.yaml"
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*/network.yaml"))

needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz is not installed")


def _laid_out(text: str) -> tuple[dict[str, tuple[float, float]], list[dict]]:
    """Node centres by name [pt, y up] and the edges (tail, head names and arrow tip)."""
    drawn = subprocess.run(["dot", "-Tjson"], input=text.encode(), check=True,
                           capture_output=True, timeout=60)
    assert not drawn.stderr, drawn.stderr.decode()
    layout = json.loads(drawn.stdout)
    names = {o["_gvid"]: o["name"] for o in layout["objects"]}
    centres = {o["name"]: tuple(map(float, o["pos"].split(","))) for o in layout["objects"]
               if "pos" in o}
    edges = []
    for edge in layout.get("edges", []):
        tip = edge["pos"].split()[0]
        point = tuple(map(float, tip[2:].split(","))) if tip.startswith("e,") else None
        edges.append({"tail": names[edge["tail"]], "head": names[edge["head"]], "tip": point})
    return centres, edges


@needs_dot
def test_levels_are_rows_inhibitions_point_up_and_fusions_below() -> None:
    ir = check_network(FLAGSHIP).ir
    centres, _ = _laid_out(to_dot(ir))
    behaviours = {b.name: b for b in ir.behaviours}
    fusions = [b for b in ir.behaviours if isinstance(b, FusionBehaviour)]
    upward = 0
    for fusion in fusions:
        channels = {c.behaviour for c in fusion.channels}
        for channel in channels:
            assert centres[channel][1] > centres[fusion.name][1], (channel, fusion.name)
            for ref in behaviours[channel].inhibition:
                if ref.node in channels and ref.kind is SignalKind.ACTIVITY:
                    # the inhibited behaviour is a level above its inhibitor
                    assert centres[channel][1] > centres[ref.node][1], (ref.node, channel)
                    upward += 1
        # uninhibited channels sit on one row, the lowest of their DOF
        free = [c for c in channels
                if not any(r.node in channels for r in behaviours[c].inhibition)]
        assert len({centres[c][1] for c in free}) == 1, free
    assert upward >= 10  # the flagship's layers inhibit one another many times
    interface = [y for name, (_, y) in centres.items() if not name.startswith("legend")]
    assert centres["interface:inputs"][1] == max(interface)
    assert centres["interface:outputs"][1] == min(interface)


@needs_dot
def test_channels_meet_at_one_point_and_are_counted() -> None:
    ir = check_network(FLAGSHIP).ir
    text = to_dot(ir)
    _, edges = _laid_out(text)
    for fusion in (b for b in ir.behaviours if isinstance(b, FusionBehaviour)):
        tips = {e["tip"] for e in edges if e["head"] == fusion.name}
        assert len([e for e in edges if e["head"] == fusion.name]) == len(fusion.channels)
        assert len(tips) == 1, (fusion.name, tips)
        assert f"{len(fusion.channels)} channels" in text


def _key_line(path: Path, name: str) -> int:
    """The 1-based line of `name:` as a YAML key in the file."""
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if re.match(rf"\s+{re.escape(name)}:", line):
            return number
    raise AssertionError(name)


@needs_dot
def test_svg_tooltips_say_file_and_line(tmp_path: Path) -> None:
    ir = check_network(FLAGSHIP).ir
    svg = subprocess.run(["dot", "-Tsvg"], input=to_dot(ir, data_edges=True).encode(),
                         check=True, capture_output=True).stdout.decode()
    tips = dict(re.findall(r'<title>([^<]+)</title>\s*<g id="a_node\d+"><a xlink:title="([^"]*)"',
                           svg))
    for node in ir.nodes:
        expected = f"{node.pos.file}:{_key_line(FLAGSHIP, node.name)}"
        assert tips[node.name].startswith(expected), (node.name, tips[node.name])


def _legend(text: str) -> str:
    return next(line for line in text.splitlines() if line.startswith("  legend ["))


def test_legend_lists_the_marks_drawn_in_plain_words() -> None:
    plain = _legend(to_dot(check_network(ROOT / "examples/01_turn_and_stop/network.yaml").ir))
    assert "stimulates" in plain and "inhibits" in plain and "hands on activity" in plain
    assert "passes a value" not in plain and "skill behaviour" not in plain
    assert "behaviour group" not in plain
    skills = check_network(ROOT / "examples/04_skills_wall_follower/network.yaml").ir
    assert "skill behaviour" in _legend(to_dot(skills))
    assert "skill: behaviour." in to_dot(skills)  # the skill's name in its box
    data = _legend(to_dot(check_network(FLAGSHIP).ir, data_edges=True))
    assert "passes a value" in data and "sensing or actuation module" in data
    grouped = _legend(to_dot(check_network(ROOT / "examples/03_grouped_drive/network.yaml").ir))
    assert "behaviour group" in grouped
    for legend in (plain, data, grouped):
        assert not re.search(r"box3d|component|record|plaintext|ellipse", legend)


@needs_dot
@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.parent.name)
def test_every_example_draws_its_data(example: Path) -> None:
    ir = check_network(example).ir
    _, plain_edges = _laid_out(to_dot(ir))
    centres, edges = _laid_out(to_dot(ir, data_edges=True))
    assert len(edges) > len(plain_edges)
    for module in ir.modules:
        assert module.name in centres
        assert any(e["head"] == module.name or e["tail"] == module.name for e in edges)
    read = {ref.port for node in ir.nodes for ref in _refs(node)
            if ref.node is None and ref.kind is SignalKind.SENSOR}
    from_inputs = [e for e in edges if e["tail"] == "interface:inputs"]
    assert len(from_inputs) >= len(read)
    assert {e["tail"] for e in edges if e["head"] == "interface:outputs"}


def _refs(node):
    if isinstance(node, ModuleIR):
        return [ref for _, ref in node.inputs]
    inputs = getattr(node, "inputs", ())
    return [getattr(i, "ref", None) or i[1] for i in inputs]


def test_legend_notes_only_what_is_drawn(tmp_path: Path) -> None:
    layered = _legend(to_dot(check_network(ROOT / "examples/01_turn_and_stop/network.yaml").ir))
    assert "constantly stimulated" in layered and "a row holds" in layered
    lone = tmp_path / "lone.yaml"
    lone.write_text("ib2c: 1\nnetwork: lone\ndt: 0.02\ninputs:\n  go: {kind: activity}\n"
                    "behaviours:\n  push:\n    stimulation: go\n    outputs: {v: 0.2}\n"
                    "    rating: 0\n    activity: iota\noutputs:\n  v: {from: push.v}\n")
    plain = _legend(to_dot(check_network(lone).ir))
    assert "constantly stimulated" not in plain and "a row holds" not in plain
    assert "delay 1" not in plain and "×n" not in plain and "hover a node" in plain
    assert "×n" in _legend(to_dot(check_network(FLAGSHIP).ir, data_edges=True))


def _degrees_of_freedom(ir) -> dict[str, set[str]]:
    """Every fusion's channels, a channel of several fusions counted with the first (the IR)."""
    claimed: set[str] = set()
    result: dict[str, set[str]] = {}
    for fusion in ir.behaviours:
        if isinstance(fusion, FusionBehaviour):
            channels = {c.behaviour for c in fusion.channels} - claimed
            claimed |= channels
            result[fusion.name] = channels | {fusion.name}
    return result


@needs_dot
@pytest.mark.parametrize("data", [False, True], ids=["activity", "data"])
@pytest.mark.parametrize("example", ["05_flagship_explorer", "08_planned_explorer"])
def test_each_degree_of_freedom_is_one_block_and_edges_between_them_are_free(
        example: str, data: bool) -> None:
    ir = check_network(ROOT / "examples" / example / "network.yaml").ir
    text = to_dot(ir, data_edges=data)
    drawn = subprocess.run(["dot", "-Tjson"], input=text.encode(), check=True,
                           capture_output=True, timeout=60)
    layout = json.loads(drawn.stdout)
    boxes = {o["name"]: tuple(map(float, o["bb"].split(","))) for o in layout["objects"]
             if o["name"].startswith("cluster_dof_")}
    centres = {o["name"]: tuple(map(float, o["pos"].split(","))) for o in layout["objects"]
               if "pos" in o}
    degrees = _degrees_of_freedom(ir)
    assert set(boxes) == {f"cluster_dof_{fusion}" for fusion in degrees}
    owner = {name: fusion for fusion, names in degrees.items() for name in names}
    for fusion, (left, bottom, right, top) in boxes.items():
        inside = {name for name, (x, y) in centres.items()
                  if left <= x <= right and bottom <= y <= top}
        # the frame holds its DOF's behaviours and fusion, and nothing else
        assert inside == degrees[fusion.removeprefix("cluster_dof_")], (fusion, inside)
    spans = sorted((box[0], box[2]) for box in boxes.values())
    for (_, right), (left, _) in zip(spans, spans[1:], strict=False):
        assert right < left, spans  # side by side, never overlapping
    fusions = [centres[f][1] for f in degrees]
    assert len(set(fusions)) == 1  # the fusions on one row below every DOF's levels
    across = 0
    for line in text.splitlines():
        found = re.match(r'\s*"([^"]+)"(?::\S+)? -> "([^"]+)"(?::\S+)? \[(.*)\];$', line)
        if not found or "style=invis" in found.group(3) or "samehead" in found.group(3):
            continue
        tail, head = found.group(1), found.group(2)
        if tail in owner and head in owner and owner[tail] != owner[head]:
            assert "constraint=false" in found.group(3), line
            across += 1
    assert across >= 1, "the example's DOFs inhibit one another"


@needs_dot
@pytest.mark.parametrize("data", [False, True], ids=["activity", "data"])
def test_a_fusion_feeding_another_has_its_frame_inside_the_other(data: bool) -> None:
    # rung 14: the forward path's fusion is a channel of the speed's maximum fusion (fig. 8.17)
    ir = check_network(ROOT / "examples" / "14_tactile_creep" / "network.yaml").ir
    text = to_dot(ir, data_edges=data)
    drawn = subprocess.run(["dot", "-Tjson"], input=text.encode(), check=True,
                           capture_output=True, timeout=60)
    assert not drawn.stderr, drawn.stderr.decode()
    for name in ir.order:  # every behaviour drawn once
        assert len(re.findall(rf'^\s*"{re.escape(name)}" \[label=', text, re.M)) == 1, name
    layout = json.loads(drawn.stdout)
    boxes = {o["name"]: tuple(map(float, o["bb"].split(","))) for o in layout["objects"]
             if o["name"].startswith("cluster_dof_")}
    inner, outer = boxes["cluster_dof_fw_fusion"], boxes["cluster_dof_v_fusion"]
    assert outer[0] <= inner[0] and inner[2] <= outer[2]
    assert outer[1] <= inner[1] and inner[3] <= outer[3]
    centres = {o["name"]: tuple(map(float, o["pos"].split(","))) for o in layout["objects"]
               if "pos" in o}
    assert centres["fw_fusion"][1] > centres["v_fusion"][1]  # the inner fusion above the outer
