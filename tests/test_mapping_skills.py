"""The map-building skills in the loop: derived sizes, the designer's checks, map images, errata."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library import registry
from ib2c.library.mapping.grid import GridGeometry, trace_rays
from ib2c.library.mapping.skills_occupancy import OccupancyGridSkill
from ib2c.library.mapping.skills_sector_map import SectorMapSkill
from ib2c.library.signature import Port, ShapeError, Signature, Size, SkillKind, infer_sizes
from tests.cpp_support import compile_cpp, have_compiler
from tests.helpers import HEADER, build_text

GRID = Signature(name="demo.grid", kind=SkillKind.SENSING, doc="",
                 inputs=(Port("map", shape=("cells",)),),
                 sizes=(Size("columns"), Size("rows"), Size("cells", range=(1, 100),
                                                            product=("columns", "rows"))))


def test_a_derived_size_is_the_product_of_its_factors():
    sizes = infer_sizes(GRID, {"columns": 4, "rows": 3}, {}, {})
    assert sizes == {"columns": 4, "rows": 3, "cells": 4 * 3}


def test_a_derived_size_cannot_be_set():
    with pytest.raises(ShapeError, match="columns·rows and cannot be set"):
        infer_sizes(GRID, {"columns": 4, "rows": 3, "cells": 12}, {}, {})


def test_a_vector_of_the_wrong_length_names_the_product():
    with pytest.raises(ShapeError, match=r"input `map` has 11 elements but `cells` = "
                                         r"columns·rows = 4 · 3 = 12"):
        infer_sizes(GRID, {"columns": 4, "rows": 3}, {"map": 11}, {})
    assert infer_sizes(GRID, {"columns": 4, "rows": 3}, {"map": 12}, {})["cells"] == 12


def test_a_derived_size_outside_its_range_says_how_it_was_computed():
    with pytest.raises(ShapeError, match=r"`cells` = columns·rows = 110 lies outside \[1, 100\]"):
        infer_sizes(GRID, {"columns": 11, "rows": 10}, {}, {})


def test_the_json_description_lists_the_product():
    sizes = registry.signature("mapping.occupancy_grid").to_json()["sizes"]
    assert [(z["name"], z["product"]) for z in sizes] == [
        ("beams", []), ("columns", []), ("rows", []), ("cells", ["columns", "rows"])]


def _network(params: str) -> str:
    return HEADER + f"""dt: 0.1
inputs:
  scan: {{unit: m, shape: [4]}}
  x: {{unit: m}}
  y: {{unit: m}}
  theta: {{unit: rad}}
sensing:
  map:
    skill: mapping.occupancy_grid
    every: 5
    inputs: {{ranges: scan, x: x, y: y, theta: theta}}
    params:
{params}
outputs:
  known: map.known
  first_cell: map.occupancy[0]
"""


def test_the_designer_computes_cells_from_columns_and_rows(tmp_path):
    result = build_text(tmp_path, _network("      columns: 160\n      rows: 120\n"))
    assert result.ir is not None, [d.message for d in result.diagnostics]
    module = next(n for n in result.ir.nodes if getattr(n, "skill", "") == "mapping.occupancy_grid")
    assert dict(module.sizes) == {"beams": 4, "columns": 160, "rows": 120, "cells": 160 * 120}
    assert module.output_shapes[0] == (160 * 120,)


def test_setting_cells_is_reported_at_the_param(tmp_path):
    text = _network("      columns: 16\n      rows: 12\n      cells: 192\n")
    result = build_text(tmp_path, text)
    errors = [d for d in result.diagnostics if d.is_error]
    # the outputs' references to the module follow as unknown lengths
    assert (errors[0].code, errors[0].line) == (
        "E214", text.splitlines().index("      cells: 192") + 1)
    assert "columns·rows" in errors[0].message and "cannot be set" in errors[0].message


def test_a_grid_beyond_the_vector_bound_is_reported_at_the_module(tmp_path):
    text = _network("      columns: 400\n      rows: 400\n")
    result = build_text(tmp_path, text)
    errors = [d for d in result.diagnostics if d.is_error]
    assert (errors[0].code, errors[0].line) == ("E213", text.splitlines().index("  map:") + 1)
    assert "`cells` = columns·rows = 160000 lies outside [1, 65536]" in errors[0].message


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_the_cpp_module_rejects_cells_that_are_not_the_product():
    program = ('#include "ib2c/skills/mapping_modules.hpp"\n'
               "int main() { ib2c::skills::OccupancyGridModule<double, 4, 3, 2, 5> m{};\n"
               "  m.reset(); return 0; }\n")
    with pytest.raises(AssertionError, match="cells must be columns"):
        compile_cpp(program)


def _occupancy(**params) -> OccupancyGridSkill:
    return OccupancyGridSkill({"beams": 3, "columns": 6, "rows": 4, "resolution": 0.5,
                               "first_angle": -0.3, "angle_increment": 0.3, **params})


def test_occupancy_output_is_row_major_along_x_and_agrees_with_the_map_image():
    module = _occupancy(origin_x=-0.2, origin_y=-0.1)
    out = [np.zeros(24), 0.0]
    module.step([np.array([1.9, 1.4, math.inf]), 0.3, 0.6, 0.2], 0.1, out)
    image = module.map_image()
    assert image.values.shape == (4, 6)
    assert (image.resolution, image.origin_x, image.origin_y) == (0.5, -0.2, -0.1)
    seen = ~np.isnan(image.values)
    assert np.array_equal(image.values[seen], out[0].reshape(4, 6)[seen])
    assert np.all(out[0].reshape(4, 6)[~seen] == 0.5)
    assert out[1] == seen.sum() / 24
    # the robot's own cell (x 0.3 → column 1, y 0.6 → row 1) is crossed by every beam
    assert out[0][1 * 6 + 1] < 0.5 and seen[1, 1]


def test_occupancy_cells_are_those_of_the_exact_traversal():
    module = _occupancy(hit_log_odds=1.0, miss_log_odds=-1.0, lowest_log_odds=-50.0,
                        highest_log_odds=50.0)
    out = [np.zeros(24), 0.0]
    ranges = np.array([1.3, 1.7, 0.9])
    pose = (0.4, 0.9, 0.35)
    module.step([ranges, *pose], 0.1, out)
    # the same beams traced by the library in its own (x, y)-indexed grid
    angles = pose[2] + np.array([-0.3, 0.0, 0.3])
    ends = np.stack([pose[0] + ranges * np.cos(angles), pose[1] + ranges * np.sin(angles)], 1)
    _, i, k, last = trace_rays(GridGeometry((6, 4), 0.5), np.array(pose[:2]), ends)
    expected = np.zeros((4, 6))
    np.add.at(expected, (k, i), np.where(last, 1.0, -1.0))
    got = np.log(out[0] / (1.0 - out[0])).reshape(4, 6)
    assert np.allclose(got, expected, atol=1e-9)


def test_an_unknown_pose_leaves_the_map_and_known_unchanged():
    module = _occupancy()
    out = [np.zeros(24), 0.0]
    module.step([np.array([1.0, 1.0, 1.0]), 0.4, 0.9, 0.0], 0.1, out)
    before = (out[0].copy(), out[1])
    module.step([np.array([0.2, 0.2, 0.2]), math.nan, 0.9, 0.0], 0.1, out)
    assert np.array_equal(out[0], before[0]) and out[1] == before[1]
    module.reset()
    module.step([np.array([0.2, 0.2, 0.2]), math.nan, 0.9, 0.0], 0.1, out)
    assert np.all(out[0] == 0.5) and out[1] == 0.0


def _sector_map(**params) -> SectorMapSkill:
    return SectorMapSkill({"beams": 3, "sectors": 3, "span": math.radians(90.0),
                           "first_angle": math.radians(-30.0),
                           "angle_increment": math.radians(30.0), **params})


def test_catalogue_artos_update_through_the_skill():
    # A15 test vector: 0.5 m cells, 5×5 grid from (0, −1.25), sensor at the origin; sectors
    # [−45°, −15°) with an echo at 1.3 m, [−15°, 15°) empty, [15°, 45°) with one at 2.1 m.
    # The catalogue's r_max is 2.0; the skill needs max_range above 2.1 to take that echo,
    # and no cell centre of the middle sector lies between 2.0 and 2.2 m.
    module = _sector_map(columns=5, rows=5, resolution=0.5, origin_y=-1.25, max_range=2.2,
                         window_x=10.0, window_y=10.0)
    out = [np.zeros(3), np.zeros(3), 0.0, 0.0, np.zeros(25)]
    module.step([np.array([1.3, math.inf, 2.1]), 0.0, 0.0, 0.0], 0.1, out)
    printed_top_row_first = [[0, 0, -1, 0, 0], [0, -1, -1, -1, 0], [-1, -1, -1, -1, 0],
                             [0, -1, 1, 0, 0], [0, 0, 0, 0, 0]]
    assert out[4].reshape(5, 5)[::-1].tolist() == printed_top_row_first
    assert out[0][1] == math.inf and out[2] == pytest.approx(1.3)
    assert out[3] == pytest.approx(math.radians(-30.0))


def test_erratum_5_47_the_echo_cell_is_absolute_not_the_printed_offset():
    # A15: pose (1.23, 0.47, 30°), δ = 0.1, an echo at 10°, 2.0 m → tile (27, 17). The printed
    # inequalities compare the absolute (M + m)·δ with the offset r·cos(·), which amounts to
    # tile (⌊r cos(φ + ψ)/δ⌋, ⌊r sin(φ + ψ)/δ⌋) = (15, 12). The skill's sectors are centred on
    # the body axis, so the beam runs along it and the heading is φ + ψ = 40°.
    module = SectorMapSkill({"beams": 1, "sectors": 1, "span": math.radians(5.0),
                             "first_angle": 0.0, "max_range": 5.0, "columns": 40, "rows": 30,
                             "resolution": 0.1, "window_x": 0.0, "window_y": 0.0})
    out = [np.zeros(1), np.zeros(1), 0.0, 0.0, np.zeros(1200)]
    module.step([np.array([2.0]), 1.23, 0.47, math.radians(40.0)], 0.1, out)
    counters = out[4].reshape(30, 40)
    printed = (math.floor(2.0 * math.cos(math.radians(40.0)) / 0.1),
               math.floor(2.0 * math.sin(math.radians(40.0)) / 0.1))
    assert printed == (15, 12)
    assert counters[17, 27] == 1 and counters[printed[1], printed[0]] == 0
    assert counters.sum() == 1


@pytest.mark.parametrize("count, span", [(48, 240.0), (24, 120.0)])
def test_erratum_sector_span_and_count_are_both_params(count, span):
    # §5.3: the text's 5° over −120…+120 is 48 sectors, the figure's 24 sectors of 5° span
    # 120°; fixing either number would give 24 sectors of 10° or 48 of 2.5°.
    module = SectorMapSkill({"beams": 361, "sectors": count, "span": math.radians(span),
                             "first_angle": -math.pi, "columns": 1, "rows": 1})
    out = [np.zeros(count), np.zeros(count), 0.0, 0.0, np.zeros(1)]
    module.step([np.full(361, math.inf), math.nan, 0.0, 0.0], 0.1, out)
    centres = np.radians(-0.5 * span + 5.0 * (np.arange(count) + 0.5))
    assert np.allclose(out[1], centres, atol=1e-12) and np.all(out[0] == math.inf)


def test_sector_clearances_subtract_the_body_and_mark_unmeasured_sectors():
    module = _sector_map(body_half_length=0.5, body_half_width=0.3, columns=1, rows=1)
    out = [np.zeros(3), np.zeros(3), 0.0, 0.0, np.zeros(1)]
    module.step([np.array([2.0, 2.0, math.nan]), math.nan, 0.0, 0.0], 0.1, out)
    border = min(0.5 / math.cos(math.radians(30.0)), 0.3 / math.sin(math.radians(30.0)))
    assert out[0][0] == pytest.approx(2.0 - border) and out[0][1] == pytest.approx(1.5)
    assert math.isnan(out[0][2]) and math.isnan(out[1][2])
    # the nearest is the oblique sector, its echo nearer the box's corner
    assert out[2] == pytest.approx(2.0 - border) and out[3] == pytest.approx(math.radians(-30.0))


def test_a_scan_without_measurements_leaves_the_map_unknown():
    module = _occupancy()
    out = [np.zeros(24), 0.0]
    module.step([np.array([math.nan, -1.0, math.nan]), 0.4, 0.9, 0.0], 0.1, out)
    assert np.all(out[0] == 0.5) and out[1] == 0.0
    assert np.isnan(module.map_image().values).all()


def test_a_robot_outside_the_grid_marks_only_the_cells_its_beams_reach():
    module = _occupancy(first_angle=0.0, angle_increment=0.01, max_range=20.0)
    out = [np.zeros(24), 0.0]
    # from 2 m left of the grid along +x on row 1: the beam enters at x = 0, ends at x = 2.2
    module.step([np.array([4.2, 4.2, 4.2]), -2.0, 0.7, 0.0], 0.1, out)
    occupancy = out[0].reshape(4, 6)
    assert np.all(occupancy[1, :4] < 0.5) and occupancy[1, 4] > 0.5
    assert np.all(occupancy[[0, 2, 3], :] == 0.5) and occupancy[1, 5] == 0.5
