"""The whole network's meta signals as z3 terms of its inputs, built on demand.

`NetworkModel(ir).activity(name)` is the z3 term of a behaviour's activity as a function of the
network inputs (each a variable over its declared range), composed through every behaviour it
depends on: expression behaviours exactly as in the proofs, fusion behaviours with their mode's
formulas, groups through their characteristic member. What cannot be composed becomes a fresh
variable over a sound range: a delayed value (its range), state (its declared range), a skill
behaviour's activity (in [0, ι] when the skill declares principle 1) and rating ([0, 1]), a
module output (its port range). So a query that is unsatisfiable here is impossible in the
network; a model is a candidate the caller replays in the interpreter.

One model serves many queries: each term is composed once, and `cone(build)` returns with the
term `build` composes the facts of just the terms it reads, transitively, so a query stays the
size of its cone however many others the model has composed before.

>>> import z3
>>> from ib2c.designer.check import check_network
>>> model = NetworkModel(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> both_idle = z3.And(model.activity("stop") == 0, model.activity("cruise") == 0)
>>> solver = z3.Solver()
>>> solver.add(*model.facts, both_idle)
>>> solver.check()
unsat
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

import z3

from ib2c.designer.ir import (
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    NetworkIR,
    Ref,
    SignalKind,
    SkillBehaviour,
)
from ib2c.designer.proofs_fusion import fused
from ib2c.designer.proofs_model import World, describe, ref_bounds
from ib2c.designer.smt import meta, number
from ib2c.designer.smt_terms import (
    greater,
    greater_equal,
    if_then_else,
    less_equal,
    multiply,
    subtract,
)
from ib2c.library import registry

T = TypeVar("T")


@dataclass(frozen=True)
class Cone(Generic[T]):
    """A composed term and what a query on it needs.

    Attributes:
        term: what the caller composed.
        facts: the facts of every term it reads, transitively, in a fixed order.
        inputs: the variables of the network inputs among them, by name.
        cut: the behaviours cut off, their terms bounded by enclosures only (empty: the
            whole cone).
    """

    term: T
    facts: list[z3.BoolRef]
    inputs: dict[str, z3.ArithRef]
    cut: tuple[str, ...] = ()


class NetworkModel:
    """Lazily composed z3 terms of every behaviour's ι, r and a.

    Attributes:
        facts: constraints every query must assert (ranges and function facts), growing as
            terms are built.
        inputs: the variable of each network input, by name.
    """

    def __init__(self, ir: NetworkIR) -> None:
        self.ir = ir
        self.facts: list[z3.BoolRef] = []
        self.inputs: dict[str, z3.ArithRef] = {}
        self._signals: dict[tuple[str, int], z3.ArithRef] = {}
        self._meta: dict[str, tuple[z3.ArithRef, z3.ArithRef, z3.ArithRef]] = {}
        self._busy: set[str] = set()
        self._fresh = 0
        # Who composed what: every fact belongs to the term being composed (a behaviour's
        # meta signals, or a variable), which records the terms it read.
        self._owners: list[object] = [None]
        self._own: dict[object, list[z3.BoolRef]] = {}
        self._reads: dict[object, list[object]] = {}
        self._signal_owner: dict[tuple[str, int], object] = {}
        self._ports: dict[str, list[str]] = {}

    def _fact(self, *facts: z3.BoolRef) -> None:
        self.facts.extend(facts)
        self._own.setdefault(self._owners[-1], []).extend(facts)

    def _read(self, owner: object) -> None:
        if owner != self._owners[-1]:
            self._reads.setdefault(self._owners[-1], []).append(owner)

    def cone(self, build: Callable[[NetworkModel], T], limit: int | None = None,
             enclosure: Callable[[str], list[z3.BoolRef]] | None = None) -> Cone[T]:
        """What `build(model)` composes, with the facts and inputs of every term it reads.

        With a `limit`, the behaviours nearest the term (breadth first) bring their facts
        until about `limit` facts are taken; each behaviour read past that is cut off: its
        facts and everything behind it are left out, and its terms are bounded by
        `enclosure(name)` instead. Fewer facts admit more models, and facts that hold of the
        terms in every model lose none: unsatisfiable on the cut cone is unsatisfiable on the
        whole one.

        Args:
            build: composes a term (or anything) from the model.
            limit: the number of facts past which behaviours are cut off (None: never).
            enclosure: facts that hold of a cut-off behaviour's terms (required with `limit`).
        """
        query = object()
        self._owners.append(query)
        try:
            term = build(self)
        finally:
            self._owners.pop()
        cut = self._cut(query, limit) if limit is not None else set()
        facts: list[z3.BoolRef] = []
        seen = {query}
        pending = [query]
        while pending:
            owner = pending.pop()
            if owner in cut:
                assert enclosure is not None and isinstance(owner, str)
                facts += enclosure(owner)
                continue
            facts += self._own.get(owner, ())
            for read in self._reads.get(owner, ()):
                if read not in seen:
                    seen.add(read)
                    pending.append(read)
        self._reads.pop(query, None)
        inputs = {name: term for name, term in self.inputs.items() if (name, 0) in seen}
        return Cone(term, facts, inputs, tuple(sorted(str(name) for name in cut)))

    def _cut(self, query: object, limit: int) -> set[object]:
        """The behaviours first read after `limit` facts, nearest first (none: the whole cone)."""
        taken = 0
        seen = {query}
        level = [query]
        cut: set[object] = set()
        while level:
            following = []
            for owner in level:
                if isinstance(owner, str) and taken >= limit:
                    cut.add(owner)
                    continue
                taken += len(self._own.get(owner, ()))
                for read in self._reads.get(owner, ()):
                    if read not in seen:
                        seen.add(read)
                        following.append(read)
            level = following
        return cut

    def terms(self, name: str) -> dict[str, z3.ArithRef]:
        """Every composed term of a behaviour, by port (`activity`, `derived.x`, an output)."""
        iota, rating, activity = self._meta[name]
        found = {"iota": iota, "target_rating": rating, "activity": activity}
        for port in self._ports.get(name, ()):
            found[port] = self._signals[(f"{name}.{port}", 0)]
        return found

    def _variable(self, prefix: str, bounds: tuple[float, float] | None) -> z3.ArithRef:
        self._fresh += 1
        term = z3.Real(f"{prefix}#{self._fresh}")
        self._bound(term, bounds)
        return term

    def _bound(self, term: z3.ArithRef, bounds: tuple[float, float] | None) -> None:
        if bounds is None:
            return
        if bounds[0] > -math.inf:
            self._fact(greater_equal(term, number(bounds[0])))
        if bounds[1] < math.inf:
            self._fact(less_equal(term, number(bounds[1])))

    def signal(self, ref: Ref) -> z3.ArithRef:
        """The term of a referenced value."""
        if ref.kind is SignalKind.CONSTANT:
            return number(ref.constant or 0.0)
        key = (ref.key, ref.delay)
        if key in self._signals:
            self._read(self._signal_owner[key])
            return self._signals[key]
        self._owners.append(key)
        try:
            term = self._compose(ref)
        finally:
            self._owners.pop()
        self._read(self._signal_owner.setdefault(key, key))
        self._signals[key] = term
        return term

    def _compose(self, ref: Ref) -> z3.ArithRef:
        if ref.delay or ref.node is None and ref.port not in {i.name for i in self.ir.inputs}:
            term = self._variable(ref.key, ref_bounds(ref, self.ir))
        elif ref.node is None:
            # Every element of a vector input is a variable of its own: `scan[3]`.
            term = z3.Real(ref.key)
            self._bound(term, ref_bounds(ref, self.ir))
            self.inputs[ref.key] = term
        else:
            term = self._port(ref)
        return term

    def _port(self, ref: Ref) -> z3.ArithRef:
        name, port = ref.node, ref.port
        assert name is not None
        node = self.ir.node(name)
        if port in ("activity", "target_rating", "iota") and name not in self._busy:
            iota, rating, activity = self.meta(name)
            return {"activity": activity, "target_rating": rating, "iota": iota}[port]
        if port.startswith("derived.") and isinstance(node, ExpressionBehaviour) \
                and name not in self._busy:
            self.meta(name)
            return self._signals[(ref.key, 0)]
        if isinstance(node, ExpressionBehaviour) and port in node.output_names \
                and name not in self._busy:
            self.meta(name)
            return self._signals[(ref.key, 0)]
        return self._variable(ref.key, ref_bounds(ref, self.ir))

    def iota(self, name: str) -> z3.ArithRef:
        """The activation term of a behaviour."""
        return self.meta(name)[0]

    def rating(self, name: str) -> z3.ArithRef:
        """The target-rating term of a behaviour."""
        return self.meta(name)[1]

    def activity(self, name: str) -> z3.ArithRef:
        """The activity term of a behaviour."""
        return self.meta(name)[2]

    def meta(self, name: str) -> tuple[z3.ArithRef, z3.ArithRef, z3.ArithRef]:
        """(ι, r, a) of a behaviour."""
        self._read(name)
        if name in self._meta:
            return self._meta[name]
        self._owners.append(name)
        try:
            return self._compose_meta(name)
        finally:
            self._owners.pop()

    def _compose_meta(self, name: str) -> tuple[z3.ArithRef, z3.ArithRef, z3.ArithRef]:
        self._busy.add(name)
        node = self.ir.node(name)
        inhibition: z3.ArithRef = number(0.0)
        for ref in node.inhibition:
            term = self.signal(ref)
            inhibition = if_then_else(greater(term, inhibition), term, inhibition)
        iota = multiply(self.signal(node.stimulation), subtract(number(1.0), inhibition))
        if isinstance(node, ExpressionBehaviour):
            result = self._expression(node, iota)
        elif isinstance(node, FusionBehaviour):
            activities = [self.signal(c.activity) for c in node.channels]
            ratings = [self.signal(c.rating) for c in node.channels]
            activity, rating = fused(node.mode, iota, activities, ratings)
            result = (iota, rating, activity)
        elif isinstance(node, GroupNode):
            _, rating, activity = self.meta(node.characteristic)
            result = (iota, rating, activity)
        else:
            result = self._skill(node, iota)
        self._meta[name] = result
        self._busy.discard(name)
        return result

    def _expression(self, node: ExpressionBehaviour, iota: z3.ArithRef):
        problem, labels = describe(node, self.ir)
        shared: dict[int, z3.ArithRef] = {}
        by_name = {local.name: local.ref for local in node.inputs}
        names = labels.variables
        for k, (kind, bounds) in enumerate(problem.variables):
            if kind == "input" and names[k] in by_name:
                shared[k] = self.signal(by_name[names[k]])
            elif kind == "source":
                continue
            else:
                shared[k] = self._variable(f"{node.name}.{names[k]}", bounds)
        world = World(problem, f"@{node.name}", shared, iota)
        self._fact(*world.encoder.side, *world.encoder.domain)
        for name, expr in zip(node.derived_names, world.raw_derived, strict=True):
            self._signals[(f"{node.name}.derived.{name}", 0)] = meta(expr)
            self._signal_owner[(f"{node.name}.derived.{name}", 0)] = node.name
            self._ports.setdefault(node.name, []).append(f"derived.{name}")
        from ib2c.designer.smt import Encoder

        encoder = Encoder(world._variable, world._bounds)
        for (name, _), expr in zip(node.outputs, problem.outputs, strict=True):
            self._signals[(f"{node.name}.{name}", 0)] = encoder.real(expr)
            self._signal_owner[(f"{node.name}.{name}", 0)] = node.name
            self._ports.setdefault(node.name, []).append(name)
        self._fact(*encoder.side)
        return iota, world.rating, world.activity

    def _skill(self, node: SkillBehaviour, iota: z3.ArithRef):
        signature = registry.signature(node.skill)
        declared = signature.properties if signature is not None else frozenset()
        rating = self._variable(f"{node.name}.target_rating", (0.0, 1.0))
        activity = self._variable(f"{node.name}.activity", (0.0, 1.0))
        if "P1" in declared:
            self._fact(activity <= iota)
        if "P2" in declared and signature is not None and signature.activity == "iota * rating":
            self._fact(activity == iota * rating)
        return iota, rating, activity
