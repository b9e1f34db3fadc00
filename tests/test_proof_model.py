"""The canonical problem of a behaviour: what each value it reads is renamed to, with its range."""

from __future__ import annotations

import dataclasses
import math

import pytest
import z3

from ib2c.designer.check import check_network
from ib2c.designer.ir import ExpressionBehaviour, ModuleIR, SkillBehaviour
from ib2c.designer.proofs_model import describe, evaluate, ref_bounds
from ib2c.library import registry

# s stimulates and is read, so the activation keeps its sources; h1 and h2 are sources only.
NETWORK = """\
ib2c: 1
network: constants
dt: 0.02

inputs:
  s: {kind: activity}
  h1: {range: [-0.5, 0.75]}
  h2: {range: [1.5, 3]}
  d: {unit: m, range: [0, 5]}

behaviours:
  b:
    stimulation: s
    inhibition: [0.25, h1, h2]
    inputs: {k: 0.5, z: 0, d: d, s: s}
    outputs: {v: 0.2}
    rating: "min(1, k * d / 5 + z + dt + 0 * s)"
    activity: iota * rating

outputs:
  v: {from: b.v}
"""


@pytest.fixture(scope="module")
def network(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "network.yaml"
    path.write_text(NETWORK)
    return check_network(path).ir


def test_constant_inputs_and_dt_become_their_numbers(network) -> None:
    problem, names = describe(network.node("b"), network)
    values = {name: 2.5 if name == "d" else 0.5 for name in names.variables}
    evaluation = evaluate(problem, [values[n] for n in names.variables], 1.0)
    assert evaluation.raw_rating == pytest.approx(min(1, 0.5 * 2.5 / 5 + 0 + 0.02))


def test_a_source_read_nowhere_else_ranges_over_its_range_within_zero_and_one(network) -> None:
    problem, names = describe(network.node("b"), network)
    sources = {name: bounds for name, (kind, bounds) in zip(names.variables, problem.variables,
                                                             strict=True) if kind == "source"}
    assert sources == {"h1": (0.0, 0.75), "h2": (1.0, 1.0)}
    assert names.stimulation == "s"
    assert names.inhibitions == (None, "h1", "h2")  # a constant has no name


def test_a_constant_without_its_number_reads_as_zero(network) -> None:
    constant = next(i.ref for i in network.node("b").inputs if i.name == "k")
    assert ref_bounds(constant, network) == (0.5, 0.5)
    assert ref_bounds(dataclasses.replace(constant, constant=None), network) == (0.0, 0.0)


def _expressions(ir):
    return [n for n in ir.nodes if isinstance(n, ExpressionBehaviour)]


@pytest.fixture(scope="module")
def explorer():
    return check_network("examples/05_flagship_explorer/network.yaml").ir


def test_a_skill_output_has_the_range_its_signature_declares_for_that_port(explorer) -> None:
    seen = set()
    for node in _expressions(explorer):
        for local in node.inputs:
            ref = local.ref
            skill = explorer.node(ref.node) if ref.node else None
            if isinstance(skill, SkillBehaviour | ModuleIR):
                declared = {p.name: p.range for p in registry.signature(skill.skill).outputs}
                assert ref_bounds(ref, explorer) == declared[ref.port], (node.name, ref.text)
                seen.add(declared[ref.port])
    assert (0.0, math.inf) in seen and (-math.pi, math.pi) in seen  # distance and bearing


class _Only:
    """A network of the one node `node`."""

    def __init__(self, node) -> None:
        self._node = node

    def node(self, name: str):
        return self._node


def test_a_port_or_skill_that_is_not_declared_has_no_range(explorer) -> None:
    skill = next(n for n in explorer.nodes if isinstance(n, SkillBehaviour | ModuleIR)
                 and n.skill == "kinematics.relative_target")
    ref = next(i.ref for n in _expressions(explorer) for i in n.inputs
               if i.ref.node == skill.name and i.ref.port == "bearing")
    assert ref_bounds(dataclasses.replace(ref, port="no_such_port"), explorer) is None
    assert ref_bounds(dataclasses.replace(ref, node="no_such_node"), explorer) is None
    unknown = _Only(dataclasses.replace(skill, skill="no.such_skill"))
    assert ref_bounds(ref, unknown) is None


@pytest.mark.parametrize("raw", [-0.5, 1.5, math.nan])
def test_a_rating_or_activity_outside_zero_and_one_is_evaluated_as_zero(raw: float) -> None:
    from tests.test_proof_precision import _problem

    problem = _problem([(-1, 2)], "v0", "v0 * iota")
    evaluation = evaluate(problem, [raw], 1.0)
    assert evaluation.rating == 0.0 and evaluation.activity == 0.0
    assert math.isnan(evaluation.raw_rating) if math.isnan(raw) else evaluation.raw_rating == raw
    for value in (0.0, 0.5, 1.0):  # the ends of [0, 1] are inside
        inside = evaluate(problem, [value], 1.0)
        assert (inside.rating, inside.activity) == (value, value)


def test_a_variable_gets_a_fact_for_each_finite_end_of_its_range_only() -> None:
    from ib2c.designer.expressions import Number
    from ib2c.designer.proofs_model import Problem, World

    problem = Problem((("input", (-math.inf, 2.0)), ("input", (0.0, math.inf)),
                       ("input", None), ("input", (-1.0, 1.0))), (0.0, 1.0), None,
                      Number(1.0), Number(0.0))
    world = World(problem, "")
    v0, v1, v3, iota = (z3.Real(name) for name in ("v0", "v1", "v3", "iota"))
    expected = [v0 <= 2, v1 >= 0, v3 >= -1, v3 <= 1, iota >= 0, iota <= 1]
    assert len(world.facts) == len(expected)
    for fact, want in zip(world.facts, expected, strict=True):
        solver = z3.Solver()
        solver.add(fact != want)
        assert solver.check() == z3.unsat, (fact, want)
