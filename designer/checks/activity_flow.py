"""Design warnings from the activity flow (book §8.3.3, §8.3.5, §8.3.6).

- `W401` a cycle of stimulation, inhibition or activity transfer (oscillation risk), with the
  whole cycle;
- `W402` a behaviour that can never be active (never stimulated, or its activity is always 0);
- `W403` a behaviour that is always fully inhibited;
- `W404` a behaviour output nobody reads;
- `W405` a network output whose final fusion can have every channel at activity 0 at once (or
  whose behaviour can be inactive): the robot keeps a stale command;
- `W406` a network output that does not pass through a fusion behaviour.

- `W409` (a note) one of these that the solver could not decide within its resource limit
  (solver steps, and the facts of a cut cone).

Impossibility (W402, W403) is proved on the composed network. Most behaviours need no solver:
a few interpreter runs over random and corner inputs show most of them active, and interval
enclosures propagated through the schedule (`MetaRanges`) prove many of the rest always 0;
affine forms (`activity_affine`) prove a behaviour idle over its own ranges where the rating
and the activity read the same inputs; and what reads the activity of a behaviour already
proved always 0 (a stimulation, every channel of a fusion) is 0 without a query.
What remains is a z3 query on one shared `NetworkModel`, each query asserting the facts of the
nearest part of its cone (`CONE_FACTS`, the rest bounded by its enclosures), with a resource
limit (`FLOW_RLIMIT`) instead of a time-out. Possibility (W405) is a z3 model of the whole cone,
replayed in the interpreter.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from fractions import Fraction
from functools import partial

import z3
from z3.z3core import Z3_ast_vector_get, Z3_ast_vector_push, Z3_solver_assert

from ib2c.designer.activity_affine import affine_activity
from ib2c.designer.activity_flow import activity_graph, cycles
from ib2c.designer.activity_ranges import MetaRanges, local_activity, resting_activity
from ib2c.designer.activity_witness import active_point
from ib2c.designer.collection import no_collections
from ib2c.designer.diagnostics import Counterexample, Diagnostic, Severity
from ib2c.designer.forking import ForkedCall
from ib2c.designer.ir import (
    ExpressionBehaviour,
    FusionBehaviour,
    GroupNode,
    ModuleIR,
    NetworkIR,
    Ref,
    SignalKind,
)
from ib2c.designer.proofs_model import World, describe
from ib2c.designer.sample_process import Samples, Seen
from ib2c.designer.smt import one_shot_solver, own_default_context, value_of, within
from ib2c.designer.smt_network import NetworkModel

FLOW_RLIMIT = 30_000
"""z3 resource units one solver query may spend: a count of its steps, not time, so the same
network gets the same verdicts on any machine; a query that runs out is reported undecided."""
OUTPUT_RLIMITS = 10
"""A network output's W405 query may spend this many times `FLOW_RLIMIT`: there are few of
them, and each asks about the whole cone of a final fusion."""
CONE_FACTS = 100
"""An impossibility query asserts the facts of the behaviours nearest its term (breadth first)
until about this many (option `flow_cone`, 0: the whole cone); the behaviours past that enter
only through the interval enclosures of their terms (`MetaRanges`), so the facts a query
asserts do not grow with the network (its composed term still reaches to the inputs). What the
cut cone does not prove impossible is undecided (a W409 note)."""
AFTER_UNDECIDED = 0.1
"""The share of `FLOW_RLIMIT` the activity question of a behaviour spends on a cut cone when
the question whether it is ever activated came out undecided. The activity's cone holds the
activation's, and on a cut cone only a refutation counts: on the generated networks of 300
to 10 000 behaviours the solver never refuted the one after the other (514 behaviours), and
those queries took a third of the rule's solver time at 10 000 behaviours. A whole cone,
where a model decides too, gets the whole limit."""
FLOW_CONTEXTS = "check"
"""Where the queries run (option `flow_contexts`): `check`, one z3 context for all queries of
the check; `query`, a fresh context per query, so that a query's verdict does not depend on
the queries asked before it (z3 numbers terms in creation order, and the terms of earlier
queries stay in a shared context). A context per query costs about 0.7 ms each, and at the
edge of the resource limit it decides other queries (bench/README.md, "Check time")."""
FLOW_SHARDS = 2
"""How many parts the impossibility questions are decided in (option `flow_shards`; 1: one
pass): the second part in a forked child on the second core (`_dead`)."""
SHARD_BEHAVIOURS = 1000
"""Networks of fewer behaviours are decided in one pass: their questions take a second or
less, about what the second part's own preparation costs."""


def check(context) -> Iterator[Diagnostic]:
    """Yield the activity-flow warnings."""
    ir: NetworkIR = context.ir
    graph = activity_graph(ir)
    yield from _cycles(ir, graph)
    yield from _unused(ir)
    samples = context.samples if context.samples is not None else Samples(ir, separate=False)
    # Samples taken here are taken before the solver's context exists, as they always were;
    # a child's are waited for once the prover is ready (they need no z3 either way).
    seen = None if samples.separate else samples.seen()
    # The queries' terms in a default context of their own: the verdicts at the edge of the
    # resource limit then do not depend on z3 work done before in the process, nor (with
    # the collector paused) on when freed terms give their ids back.
    with own_default_context(), no_collections():
        prover = _Prover(ir, int(context.options.get("flow_rlimit", FLOW_RLIMIT)),
                         int(context.options.get("flow_cone", CONE_FACTS)),
                         context.options.get("flow_contexts", FLOW_CONTEXTS) == "query")
        found = [*_dead(ir, seen if seen is not None else samples.seen(), prover,
                        int(context.options.get("flow_shards", FLOW_SHARDS))),
                 *_outputs(ir, prover)]
    yield from found


def _warning(ref_pos, code: str, message: str, **extra) -> Diagnostic:
    return ref_pos.diagnostic(code, message, severity=Severity.WARNING, **extra)


def _cycles(ir: NetworkIR, graph) -> Iterator[Diagnostic]:
    for cycle in cycles(graph):
        ring = [*cycle, cycle[0]]
        related = []
        for u, v in zip(ring, ring[1:], strict=False):
            data = min(graph.get_edge_data(u, v).values(), key=lambda d: d["kind"])
            related.append((data["pos"].file, data["pos"].line, data["pos"].column,
                            f"{u} → {v} ({data['kind']}{', delayed' if data['delay'] else ''})"))
        first = graph.nodes[cycle[0]]["pos"]
        yield first.diagnostic(
            "W401", f"activity flows in a cycle: {' → '.join(ring)} (oscillation risk)",
            severity=Severity.WARNING, related=tuple(related),
            hint="break the cycle, or make sure the loop settles (book §8.3.6)")


def _references(ir: NetworkIR) -> list[Ref]:
    refs: list[Ref] = [o.ref for o in ir.outputs]
    for node in ir.nodes:
        if isinstance(node, ExpressionBehaviour):
            refs += [local.ref for local in node.inputs]
        elif isinstance(node, FusionBehaviour):
            refs += [v for c in node.channels for v in c.values]
        elif isinstance(node, GroupNode):
            refs += [r for _, r in node.outputs]
        else:
            refs += [r for _, r in getattr(node, "inputs", ())]
    return refs


def _unused(ir: NetworkIR) -> Iterator[Diagnostic]:
    used = {r.key for r in _references(ir)}
    for node in ir.behaviours:
        for name in node.output_names:
            if f"{node.name}.{name}" in used:
                continue
            pos = dict(node.outputs)[name].pos if isinstance(node, ExpressionBehaviour) \
                else node.pos
            yield _warning(pos, "W404", f"output `{name}` of `{node.name}` is never used",
                           hint="connect it, or remove it")


class _Prover:
    """The solver queries of the rule, on one model whose terms all queries share.

    The queries run in the context their terms were made in, which `check` makes a fresh
    default context for the rule: z3 numbers its terms in creation order and breaks ties by
    those numbers, so a query could come out differently after other work in the same
    process. With `fresh_contexts`, each query gets a context of its own, its facts translated
    into it: then it does not depend on the queries asked before it either (asking one
    question fewer cannot change the next).
    """

    def __init__(self, ir: NetworkIR, rlimit: int, cone_facts: int,
                 fresh_contexts: bool = False, ranges: MetaRanges | None = None) -> None:
        self.ir = ir
        self.rlimit = rlimit
        self.cone_facts = cone_facts
        self.fresh_contexts = fresh_contexts
        self.model = NetworkModel(ir)
        self.ranges = ranges if ranges is not None else MetaRanges(ir)
        self._strategy: tuple[z3.Context, z3.Tactic] | None = None
        self._enclosures: dict[str, list[z3.BoolRef]] = {}
        self._answers: dict[tuple, bool | None] = {}

    def alike(self) -> _Prover:
        """A prover with the same limits and enclosures and no terms, answers or history.

        Its terms are made in the default context of the moment.
        """
        return _Prover(self.ir, self.rlimit, self.cone_facts, self.fresh_contexts, self.ranges)

    def check(self, facts: list[z3.BoolRef], share: float = 1) -> tuple[z3.CheckSatResult,
                                                                         z3.Solver]:
        """z3's verdict on `facts` (terms of the default context), and the solver.

        The query may spend `share` times the resource limit; it runs in `solver.ctx`.
        """
        if not self.fresh_contexts:
            # In the context the facts were made in, one `default` tactic for every query.
            context = facts[0].ctx
            if self._strategy is None or self._strategy[0] is not context:
                self._strategy = (context, z3.Tactic("default", context))
            solver = self._strategy[1].solver()
            solver.set("rlimit", max(1, int(self.rlimit * share)))
            # The facts are z3 booleans already: asserting them through the C API spares
            # `Solver.add` its conversion of each, a third of a query's time.
            for fact in facts:
                Z3_solver_assert(context.ref(), solver.solver, fact.as_ast())
            return solver.check(), solver
        context = z3.Context()
        solver = one_shot_solver(context)
        solver.set("rlimit", max(1, int(self.rlimit * share)))
        source = z3.AstVector(ctx=facts[0].ctx)
        for fact in facts:
            Z3_ast_vector_push(source.ctx.ref(), source.vector, fact.as_ast())
        vector = source.translate(context).vector
        for k in range(len(facts)):
            Z3_solver_assert(context.ref(), solver.solver,
                             Z3_ast_vector_get(context.ref(), vector, k))
        return solver.check(), solver

    def solve(self, condition: Callable[[NetworkModel], z3.BoolRef], share: float = 1,
              limit: int | None = None):
        """z3's verdict on `condition(model)` with the facts of its cone, the solver, the cone.

        The query may spend `share` times the resource limit; with a `limit`, its cone is
        cut off after about that many facts (`NetworkModel.cone`).
        """
        cone = self.model.cone(condition, limit, self._enclosure)
        return (*self.check([cone.term, *cone.facts], share), cone)

    def _enclosure(self, name: str) -> list[z3.BoolRef]:
        """Facts bounding every term of a behaviour by its interval enclosure."""
        if name not in self._enclosures:
            facts = []
            for port, term in self.model.terms(name).items():
                box = self.ranges.port(name, port)
                facts += within(term, _decimal_safe(box.lo, -math.inf),
                                _decimal_safe(box.hi, math.inf))
            self._enclosures[name] = facts
        return self._enclosures[name]

    def impossible(self, condition: Callable[[NetworkModel], z3.BoolRef],
                   question: tuple | None = None, cut_share: float = 1) -> bool | None:
        """True when `condition(model)` is unsatisfiable, False when it is not, None: undecided.

        The cone is cut at `cone_facts` facts (0: never): what a cut cone does not prove
        impossible is undecided, as its models may not be the network's. A `question` names
        a condition other behaviours ask too (a stimulation source shared by many): its
        answer is kept for them, the same query on the same cone. On a cut cone, where only
        a refutation counts, the query may spend `cut_share` times the resource limit.
        """
        if question in self._answers:
            return self._answers[question]
        cone = self.model.cone(condition, self.cone_facts or None, self._enclosure)
        result = self.check([cone.term, *cone.facts], cut_share if cone.cut else 1)[0]
        answer = True if result == z3.unsat else \
            None if result == z3.unknown or cone.cut else False
        if question is not None:
            self._answers[question] = answer
        return answer

    def proved(self, question: tuple) -> bool:
        """Whether the condition named `question` was already proved impossible."""
        return self._answers.get(question) is True

    def locally_idle(self, node) -> bool | None:
        """Whether the activity is 0 over the behaviour's own ranges (None: undecided).

        Sound for the network: its own ranges enclose what the network feeds it.
        """
        if not isinstance(node, ExpressionBehaviour):
            return False
        problem, _ = describe(node, self.ir)
        if local_activity(problem).hi <= 0:
            return True
        if active_point(problem) is not None:
            return False
        if affine_activity(problem).hi <= 0:
            return True
        world = World(problem, "")
        result = self.check([*world.constraints(), world.activity > 0])[0]
        return None if result == z3.unknown else result == z3.unsat


def _decimal_safe(end: float, toward: float) -> float:
    """An enclosure's end, an ulp wider where the double is not its shortest decimal.

    The terms read literals as their decimals (0.07 is 7/100), the enclosures as doubles
    (0.07000000000000000666…): an end taken from a literal could exclude the terms' own value
    and make the facts contradict. Ends such as 0, 1 or 0.5 are the same number either way
    and stay, so that a value proved 0 stays 0.
    """
    if not math.isfinite(end) or Fraction(repr(end)) == Fraction(end):
        return end
    return math.nextafter(end, toward)


def _positive(ref: Ref, model: NetworkModel) -> z3.BoolRef:
    return model.signal(ref) > 0


def _activated(node, model: NetworkModel) -> z3.BoolRef:
    return model.iota(node.name) > 0


def _active(node, model: NetworkModel) -> z3.BoolRef:
    return model.activity(node.name) > 0


def _below_full(ref: Ref, model: NetworkModel) -> z3.BoolRef:
    return model.signal(ref) < 1


def _all_idle(channels: list[Ref], model: NetworkModel) -> z3.BoolRef:
    return z3.And(*[model.signal(r) == 0 for r in channels])


def _follows_iota(node, ir: NetworkIR) -> bool:
    """Whether the activity is 0 whenever ι is (a fusion's is ι times its channels' bound)."""
    if isinstance(node, FusionBehaviour):
        return True
    if isinstance(node, ExpressionBehaviour):
        return resting_activity(describe(node, ir)[0]).hi <= 0
    return False


def _silent(ref: Ref, silent: set[str]) -> bool:
    """Whether `ref` is the undelayed activity of a behaviour already proved always 0."""
    return ref.port == "activity" and not ref.delay and ref.node in silent


def _dead(ir: NetworkIR, seen: Seen, prover: _Prover, shards: int) -> list[Diagnostic]:
    """W402, W403 and W409 of every behaviour never seen active, in the network's order.

    With `shards` of 2 on a network of `SHARD_BEHAVIOURS` or more, the later part of the
    behaviours asked about (`_halves`) is decided in a prover of its own, in a fresh context,
    by a forked child while this process decides the earlier part (where no child may be
    forked, this process decides the later part first, from the state a child starts from:
    the same verdicts; a child that fails has its part decided here after the earlier one,
    where a question at the edge of the resource limit can come out otherwise). That part
    does not see the earlier part's proofs; where one of them gives a verdict without a query
    (`_shortcut`), the behaviour is decided again here, after the earlier part, as a single
    pass would have.
    """
    asked = [node for node in ir.behaviours if node.name not in seen.active]
    silent: set[str] = set()
    if shards < 2 or len(ir.behaviours) < SHARD_BEHAVIOURS or len(asked) < 2:
        return [d for node in asked for d in _verdict(node, ir, seen, prover, silent)]
    first, second = _halves(asked)
    child = ForkedCall.start(partial(_shard, ir, second, seen, prover))
    # Without a child the second part runs first, from the state a child would start from.
    answer = _shard(ir, second, seen, prover) if child is None else None
    try:
        found = {node.name: _verdict(node, ir, seen, prover, silent) for node in first}
        if child is not None:
            answer = child.answer()
    finally:
        if child is not None:
            child.close()
    if not _answers_for(answer, second):
        answer = _shard(ir, second, seen, prover)
    assert isinstance(answer, dict)
    for node in second:
        diagnostics, proved_silent = answer[node.name]
        if not proved_silent and _shortcut(node, seen, prover, silent):
            diagnostics = _verdict(node, ir, seen, prover, silent)
        elif proved_silent:
            silent.add(node.name)
        found[node.name] = diagnostics
    return [d for node in asked for d in found[node.name]]


def _halves(asked: list) -> tuple[list, list]:
    """The behaviours asked about, cut where the estimated work of both parts is equal.

    Later behaviours have larger cones: with the cut at 55 %, a behaviour's questions took
    1.45 to 1.5 times as long in the second part as in the first (process time of each part,
    generated networks of 2000 and 10 000 behaviours). The estimate lets the cost grow from
    1 to 2 along the list (1.47 times between those parts), which cuts it at 58 %.
    Deterministic: the same network is cut alike anywhere.
    """
    count = len(asked)
    total = count + (count - 1) / 2
    cut, done = 0, 0.0
    while cut < count - 1 and done + 1 + cut / count <= total / 2:
        done += 1 + cut / count
        cut += 1
    cut = max(1, cut)
    return asked[:cut], asked[cut:]


def _shard(ir: NetworkIR, nodes: list, seen: Seen, prover: _Prover
           ) -> dict[str, tuple[list[Diagnostic], bool]]:
    """Each behaviour's diagnostics, and whether it was proved always 0.

    They are decided in a prover of their own, whose terms live in a fresh default context.
    """
    with own_default_context():
        own = prover.alike()
        silent: set[str] = set()
        return {node.name: (_verdict(node, ir, seen, own, silent), node.name in silent)
                for node in nodes}


def _answers_for(answer: object, nodes: list) -> bool:
    """Whether a child's answer holds a verdict for every behaviour of its part."""
    return isinstance(answer, dict) and all(
        isinstance(answer.get(node.name), tuple) and len(answer[node.name]) == 2
        and isinstance(answer[node.name][0], list) for node in nodes)


def _shortcut(node, seen: Seen, prover: _Prover, silent: set[str]) -> bool:
    """Whether a proof of an earlier behaviour decides `node` without a query (`_verdict`)."""
    source = node.stimulation
    if node.name not in seen.activated and (
            _silent(source, silent) or prover.proved(_positive_question(source))
            or _blocked_by_proof(node, prover)):
        return True
    return _fusion_of_silent(node, silent)


def _positive_question(source: Ref) -> tuple:
    """The name of the question whether `source` is ever positive (shared by its readers)."""
    return ("positive", source.key, source.delay)


def _below_full_question(source: Ref) -> tuple:
    """The name of the question whether `source` is ever below 1 (shared by its readers)."""
    return ("below full", source.key, source.delay)


def _blocked_by_proof(node, prover: _Prover) -> bool:
    """Whether a source proved always fully active blocks ι = s · (1 − max inhibition).

    That needs no query when s is never negative.
    """
    return prover.ranges.signal(node.stimulation).lo >= 0 and any(
        prover.proved(_below_full_question(r)) for r in node.inhibition)


def _fusion_of_silent(node, silent: set[str]) -> bool:
    """Whether `node` is a fusion whose channels are all proved always 0.

    A fusion's activity is at most ι · min(1, Σ a_c) in every mode (`MetaRanges`).
    """
    return isinstance(node, FusionBehaviour) and all(_silent(c.activity, silent)
                                                     for c in node.channels)


def _verdict(node, ir: NetworkIR, seen: Seen, prover: _Prover, silent: set[str]
             ) -> list[Diagnostic]:
    """The W402, W403 or W409 of one behaviour never seen active.

    Adds it to `silent` when its activity is proved always 0: what reads it then needs no
    query to see 0.
    """
    ranges = prover.ranges
    undecided = []
    activation_undecided = False
    idle = prover.locally_idle(node)
    if idle:
        silent.add(node.name)
        return [_warning(node.activity.pos, "W402", f"`{node.name}` can never be active: its "
                         "activity is 0 over every input in range",
                         hint="check its activity and rating expressions")]
    if idle is None:
        undecided.append("whether its activity is 0 over every input in range")
    if node.name not in seen.activated:
        source = node.stimulation
        never = ranges.signal(source).hi <= 0 or _silent(source, silent) or \
            prover.impossible(partial(_positive, source), _positive_question(source))
        if never:
            if _follows_iota(node, ir):
                silent.add(node.name)
            return [_warning(node.stimulation.pos, "W402", f"`{node.name}` is never "
                             f"stimulated (`{node.stimulation.text}` is always 0), so it is "
                             "never active")]
        if never is None:
            undecided.append("whether it is ever stimulated")
        blocked = ranges.iota(node.name).hi <= 0 or _blocked_by_proof(node, prover) \
            or prover.impossible(partial(_activated, node))
        if blocked:
            if _follows_iota(node, ir):
                silent.add(node.name)
            # Only the first source always fully active is named: asking of the others
            # would only cost queries.
            blocker = next((r.text for r in node.inhibition
                            if ranges.signal(r).lo >= 1
                            or prover.impossible(partial(_below_full, r),
                                                 _below_full_question(r))), None)
            by = f" by `{blocker}`, which is always fully active" if blocker else ""
            return [_warning(node.pos, "W403", f"`{node.name}` is always fully inhibited{by}; "
                             "it can never act", hint="check the inhibition sources")]
        if blocked is None:
            undecided.append("whether it is always fully inhibited")
            activation_undecided = True
    # After an undecided activation question the activity question, whose cone holds
    # the activation's, gets a share of the limit when cut (`AFTER_UNDECIDED`).
    dead = ranges.activity(node.name).hi <= 0 or _fusion_of_silent(node, silent) \
        or prover.impossible(
        partial(_active, node), cut_share=AFTER_UNDECIDED if activation_undecided else 1)
    if dead:
        silent.add(node.name)
        return [_warning(node.pos, "W402", f"`{node.name}` can never be active: its activity "
                         "is 0 over every reachable input", hint="check its activity expression")]
    if dead is None:
        undecided.append("whether its activity is 0 over every reachable input")
    if not undecided:
        return []
    return [node.pos.diagnostic(
        "W409", f"`{node.name}` was never seen active, and the solver could not decide "
        f"{', nor '.join(undecided)} within its resource limit", severity=Severity.NOTE,
        hint="tighten the ranges of what it reads, or raise `flow_rlimit` or `flow_cone`")]


def _final(ir: NetworkIR, ref: Ref) -> tuple[list, str | None]:
    """The behaviours a network output comes from, and whether it passes a fusion."""
    if ref.node is None or ref.kind not in (SignalKind.CONTROL, SignalKind.ACTUATION):
        return [], None
    node = ir.node(ref.node)
    if isinstance(node, FusionBehaviour):
        return [node], "fusion"
    if isinstance(node, GroupNode):
        inner = dict(node.outputs).get(ref.port)
        return _final(ir, inner) if inner is not None else ([], None)
    if isinstance(node, ModuleIR):
        found: list = []
        kinds = set()
        for _, r in node.inputs:
            nodes, kind = _final(ir, r)
            found += nodes
            kinds.add(kind)
        kinds.discard(None)
        return found, ("fusion" if kinds == {"fusion"} else "behaviour") if kinds else None
    return [node], "behaviour"


def _outputs(ir: NetworkIR, prover: _Prover) -> Iterator[Diagnostic]:
    for output in ir.outputs:
        nodes, kind = _final(ir, output.ref)
        if not nodes:
            continue
        if kind == "behaviour":
            names = ", ".join(f"`{n.name}`" for n in nodes if not isinstance(n, FusionBehaviour))
            yield _warning(output.ref.pos, "W406", f"network output `{output.name}` comes from "
                           f"{names} without a fusion behaviour",
                           hint="coordinate every actuator value with a fusion behaviour "
                                "(book §8.3.5)")
        channels = []
        for n in nodes:
            channels += [c.activity for c in n.channels] if isinstance(n, FusionBehaviour) \
                else [Ref(n.name, "activity", SignalKind.ACTIVITY, n.pos, n.name)]
        who = ", ".join(sorted({r.text for r in channels}))
        result, solver, cone = prover.solve(partial(_all_idle, channels), OUTPUT_RLIMITS)
        if result == z3.unknown:
            yield output.ref.pos.diagnostic(
                "W409", f"whether network output `{output.name}` can be left with no active "
                f"behaviour ({who} all at activity 0) was not decided within the solver's "
                "resource limit", severity=Severity.NOTE, hint="raise `flow_rlimit`")
            continue
        if result != z3.sat:
            continue
        found = solver.model()
        values = tuple((name, value_of(found, term if term.ctx is solver.ctx
                                       else term.translate(solver.ctx)))
                       for name, term in cone.inputs.items())
        yield _warning(output.ref.pos, "W405", f"network output `{output.name}` can be left "
                       f"with no active behaviour ({who} all at activity 0): the robot keeps "
                       "a stale command", counterexample=Counterexample(values),
                       hint="add a constantly stimulated fallback channel, inhibited by the "
                            "others")
