"""Random valid behaviour networks for differential tests and benchmarks.

`generate_network(behaviours, seed)` returns the YAML text of a network that passes
`ib2c check` without errors and exercises every construct the runtime and generated code
must agree on: expression behaviours with random expressions over inputs and params drawn
from the function catalogue, fusion behaviours of all three modes (including fusions of
fusions and channels that are derived activities), delayed edges (also backwards, closing
loops), internal state, derived activities, priority inhibition chains, library skills,
sensing and actuation modules and, with `groups=True`, group uses.

The `profile` chooses the expression mix (`tests/network_expressions.py`): `heavy` (the
default, several libm calls per behaviour, the widest coverage, used by the differential
tests) or `typical` (ramps, clamps, min/max, gains, comparisons and fusion with an occasional
trigonometric function, as in real networks; the benchmark's default).

Principles hold by construction: ratings are built from `ramp`, `sigmoid`, `clamp` and
`min(…, 1)`, activities are `iota` times a function of the rating that stays in [0, 1],
derived activities never exceed the activity, and stimulation and inhibition only read
activities. The text depends only on the arguments, never on the hash seed.

>>> text = generate_network(10, seed=3)
>>> text.startswith("ib2c: 1") and "fusion:" in text
True
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from pathlib import Path

from tests.network_expressions import EXPRESSIONS, PROFILES

FUSION_MODES = ("maximum", "weighted_average", "weighted_sum")


@dataclass
class _Behaviour:
    """What later behaviours may read of an earlier one."""

    name: str
    kind: str  # "expression", "fusion", "group", "skill"
    outputs: tuple[str, ...] = ("u",)
    derived: tuple[str, ...] = ()


@dataclass
class _Network:
    """The parts of one network while it is generated."""

    rng: random.Random
    inputs: list[str]
    params: list[str]
    profile: str = "heavy"
    module_values: list[str] = field(default_factory=list)
    behaviours: list[_Behaviour] = field(default_factory=list)
    names: list[str] = field(default_factory=list)  # every behaviour name, declared or not yet

    def number(self, lo: float = -2.0, hi: float = 2.0) -> str:
        """A short literal in [lo, hi]."""
        return repr(round(self.rng.uniform(lo, hi), 2))


_DERIVED = ("activity * 0.5", "min(activity, rating)", "activity")


def _quote(text: str) -> str:
    return f'"{text}"'


def _ref(network: _Network, rng: random.Random) -> str:
    """What a local input of an expression behaviour reads."""
    choice = rng.random()
    earlier = [b for b in network.behaviours if "u" in b.outputs]
    if choice < 0.45 or not (earlier or network.module_values):
        return rng.choice(network.inputs)
    if choice < 0.6 and network.module_values:
        return rng.choice(network.module_values)
    if choice < 0.7 and earlier:
        return f"{rng.choice(earlier).name}.target_rating"
    if choice < 0.85 and earlier:
        source = rng.choice(earlier)
        return f"{{from: {source.name}.u, delay: 1, init: {network.number()}}}"
    if earlier:
        return f"{rng.choice(earlier).name}.u"
    return rng.choice(network.inputs)


def _earlier_ref(network: _Network, rng: random.Random) -> str | None:
    """An input (one in five), or an earlier behaviour's output (delayed one in five) or
    target rating; None before the first behaviour with an output."""
    earlier = [b for b in network.behaviours if "u" in b.outputs]
    choice = rng.random()
    if not earlier or choice < 0.2:
        return None
    source = rng.choice(earlier)
    if choice < 0.35:
        return f"{source.name}.target_rating"
    if choice < 0.5:
        return f"{{from: {source.name}.u, delay: 1, init: {network.number()}}}"
    return f"{source.name}.u"


def _stimulation(network: _Network, rng: random.Random) -> str:
    choice = rng.random()
    earlier = network.behaviours
    if choice < 0.55 or not earlier:
        return "1"
    if choice < 0.75:
        return "go"
    source = rng.choice(earlier)
    if source.derived and rng.random() < 0.5:
        return f"{source.name}.derived.{source.derived[0]}"
    if rng.random() < 0.15:
        return f"{{from: {rng.choice(network.names)}, delay: 1}}"
    return source.name


def _inhibition(network: _Network, rng: random.Random, chain: list[str]) -> list[str]:
    refs = list(chain)
    earlier = network.behaviours
    if earlier and rng.random() < 0.3:
        refs.append(rng.choice(earlier).name)
    if rng.random() < 0.1:
        refs.append(f"{{from: {rng.choice(network.names)}, delay: 1}}")
    return list(dict.fromkeys(refs))


def _expression_behaviour(network: _Network, name: str, chain: list[str]) -> list[str]:
    rng = network.rng
    typical = network.profile == "typical"
    locals_ = [f"x{k}" for k in range(rng.randrange(2 if typical else 1, 4))]
    if typical:
        # A typical behaviour reads a sensed value and what other behaviours computed.
        use_module = network.module_values and rng.random() < 0.05
        refs = [rng.choice(network.module_values if use_module else network.inputs)]
        refs += [_earlier_ref(network, rng) or rng.choice(network.inputs)
                 for _ in locals_[1:]]
    else:
        refs = [_ref(network, rng) for _ in locals_]
    # Integrated module values are unbounded: the heading is read through wrap_angle, the
    # position (in m, which wrap_angle does not take) through clamp; times a literal 1, so the
    # value has whatever unit the random expression around it needs.
    leaves = [(f"(wrap_angle({x}) * 1)" if ref == "dr.theta" else f"(clamp({x}, -10, 10) * 1)")
              if "." in ref and ref.split(".")[0] in ("dr",) else x
              for x, ref in zip(locals_, refs, strict=True)]
    own_params = ["gain"] if rng.random() < 0.3 else []
    state = ["s0"] if rng.random() < 0.3 else []
    kind = EXPRESSIONS[network.profile]
    expressions = kind(rng, leaves + own_params, network.params + own_params)
    with_state = kind(rng, leaves + own_params + state, network.params + own_params)
    lines = [f"  {name}:", f"    stimulation: {_stimulation(network, rng)}"]
    inhibition = _inhibition(network, rng, chain)
    if inhibition:
        lines.append(f"    inhibition: [{', '.join(inhibition)}]")
    bound = ", ".join(f"{x}: {r}" for x, r in zip(locals_, refs, strict=True))
    lines.append(f"    inputs: {{{bound}}}")
    if own_params:
        gain = network.number(0.5, 2.0)
        lines.append(f"    params: {{gain: {{value: {gain}, range: [0.5, 2]}}}}")
    outputs = ["u"] + (["w"] if rng.random() < 0.3 else [])
    lines.append("    outputs:")
    lines += [f"      {o}: {_quote(with_state.value(3))}" for o in outputs]
    lines.append(f"    rating: {_quote(expressions.unit())}")
    lines.append(f"    activity: {_quote(expressions.activity())}")
    derived = ("d0",) if rng.random() < 0.3 else ()
    if derived:
        lines.append(f"    derived: {{d0: {_quote(rng.choice(_DERIVED))}}}")
    if state:
        target = rng.choice([expressions.value(1), "activity", "rating"])
        lines.append(f"    state: {{s0: {{init: {network.number()}, "
                     f"next: {_quote(f's0 + 0.25 * ({target} - s0)')}}}}}")
    network.behaviours.append(_Behaviour(name, "expression", tuple(outputs), derived))
    return lines


def _fusion_behaviour(network: _Network, name: str) -> list[str] | None:
    rng = network.rng
    candidates = [b for b in network.behaviours if "u" in b.outputs]
    if len(candidates) < 2:
        return None
    chosen = rng.sample(candidates, min(len(candidates), rng.randrange(2, 5)))
    channels = [f"{b.name}.derived.{b.derived[0]}" if b.derived and rng.random() < 0.4
                else b.name for b in chosen]
    fuse = ["u", "w"] if all("w" in b.outputs for b in chosen) else ["u"]
    lines = [f"  {name}:", f"    fusion: {rng.choice(FUSION_MODES)}",
             f"    channels: [{', '.join(channels)}]", f"    fuse: [{', '.join(fuse)}]",
             f"    stimulation: {_stimulation(network, rng)}"]
    network.behaviours.append(_Behaviour(name, "fusion", tuple(fuse)))
    return lines


def _skill_behaviour(network: _Network, name: str) -> list[str]:
    rng = network.rng
    if rng.random() < 0.5:
        skill, port, output = "behaviour.stop_at_distance", "distance", "v"
        params = f"{{d_stop: {network.number(0.1, 0.4)}, d_slow: {network.number(0.8, 1.5)}}}"
    else:
        skill, port, output = "behaviour.turn_to_bearing", "bearing", "omega"
        params = f"{{beta_max: {network.number(0.3, 1.0)}}}"
    lines = [f"  {name}:", f"    skill: {skill}", f"    stimulation: {_stimulation(network, rng)}",
             f"    inputs: {{{port}: {rng.choice(network.inputs)}}}", f"    params: {params}"]
    network.behaviours.append(_Behaviour(name, "skill", (output,)))
    return lines


def group_file(variant: int) -> str:
    """A group file: members stimulated by the group, fused by a characteristic fusion.

    >>> "characteristic: fused" in group_file(1)
    True
    """
    mode = FUSION_MODES[variant % 3]
    return "\n".join([
        "ib2c: 1", f"network: random_group_{variant}", "inputs:",
        "  x: {range: [-2, 2]}", "params:", f"  k: {{value: {0.5 + 0.25 * variant}}}",
        "behaviours:",
        "  near:", "    stimulation: group", "    inputs: {e: x}",
        "    outputs: {u: \"clamp(k * e, -1, 1)\"}", "    rating: \"ramp(e, 0, k)\"",
        "    activity: \"iota * rating\"",
        "  far:", "    stimulation: group", "    inhibition: [near]", "    inputs: {e: x}",
        "    outputs: {u: \"-e / (1 + abs(e))\"}", "    rating: \"sigmoid(e, k, -k)\"",
        "    activity: \"iota * max(0.2, rating)\"",
        "  fused:", f"    fusion: {mode}", "    channels: [near, far]", "    fuse: [u]",
        "    stimulation: group",
        "interface:", "  characteristic: fused",
        "outputs:", "  u: {from: fused.u}", ""])


def _group_behaviour(network: _Network, name: str, variant: int) -> list[str]:
    rng = network.rng
    lines = [f"  {name}:", f"    group: groups/random_group_{variant}.yaml",
             f"    stimulation: {_stimulation(network, rng)}",
             f"    inputs: {{x: {rng.choice(network.inputs)}}}",
             f"    params: {{k: {network.number(0.3, 1.5)}}}"]
    network.behaviours.append(_Behaviour(name, "group"))
    return lines


def _kinds(behaviours: int, rng: random.Random, groups: bool) -> list[str]:
    kinds = []
    for index in range(behaviours):
        roll = rng.random()
        if index >= 2 and roll < 0.22:
            kinds.append("fusion")
        elif groups and roll < 0.32:
            kinds.append("group")
        elif behaviours >= 10 and roll < 0.38:
            kinds.append("skill")
        else:
            kinds.append("expression")
    return kinds


def network_name(behaviours: int, seed: int, profile: str = "heavy") -> str:
    """The name of a generated network (and the stem of its file).

    >>> network_name(10, 1), network_name(10, 1, "typical")
    ('random_10_1', 'typical_10_1')
    """
    return f"{'random' if profile == 'heavy' else profile}_{behaviours}_{seed}"


def generate_files(behaviours: int, seed: int, *, groups: bool = False,
                   profile: str = "heavy") -> dict[str, str]:
    """The network's YAML text under `network.yaml` and the group files it uses.

    Args:
        behaviours: number of behaviours declared in the network file (group uses count once).
        seed: the random seed; equal arguments give equal texts.
        groups: also use group files (written under `groups/`).
        profile: the expression mix, `heavy` or `typical` (`tests/network_expressions.py`).

    Returns:
        Relative path → file text.

    >>> sorted(generate_files(12, 1, groups=True))[0]
    'groups/random_group_0.yaml'
    """
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r} (choose from {', '.join(PROFILES)})")
    rng = random.Random(seed)
    inputs = [f"in{k}" for k in range(max(2, min(8, behaviours // 6 + 2)))]
    params = ["k0", "k1"]
    network = _Network(rng, inputs, params, profile)
    kinds = _kinds(behaviours, rng, groups)
    network.names = [f"b{k}_{kind[:3]}" for k, kind in enumerate(kinds)]
    lines = ["ib2c: 1", f"network: {network_name(behaviours, seed, profile)}",
             f"doc: Random network with {behaviours} behaviours (seed {seed}"
             f"{'' if profile == 'heavy' else ', ' + profile + ' mix'}).",
             "dt: 0.05",
             "inputs:"]
    ranges = ("[-2, 2]", "[0, 5]", "[-3.1416, 3.1416]")
    lines += [f"  {name}: {{range: {ranges[k % 3]}}}" for k, name in enumerate(inputs)]
    lines += ["  go: {kind: activity}", "params:", "  k0: {value: 0.8, range: [0.5, 1.5]}",
              "  k1: 1.5"]
    if behaviours >= 10:
        lines += ["sensing:", "  dr:", "    skill: localization.dead_reckoning",
                  f"    inputs: {{v: {inputs[0]}, omega: {inputs[1]}}}", "    every: 2"]
        network.module_values = ["dr.x", "dr.theta"]
    lines.append("behaviours:")
    chain: list[str] = []
    variants: set[int] = set()
    for name, kind in zip(network.names, kinds, strict=True):
        block = None
        if kind == "fusion":
            block = _fusion_behaviour(network, name)
        elif kind == "group":
            variant = rng.randrange(3)
            variants.add(variant)
            block = _group_behaviour(network, name, variant)
        elif kind == "skill":
            block = _skill_behaviour(network, name)
        if block is None:
            # A priority chain: each member is inhibited by all earlier members.
            if len(chain) >= 4 or rng.random() < 0.4:
                chain = []
            block = _expression_behaviour(network, name, chain)
            chain.append(name)
        lines += block
    with_u = [b for b in network.behaviours if "u" in b.outputs]
    fusions = [b for b in with_u if b.kind == "fusion"] or with_u
    chosen = fusions[-3:]
    if behaviours >= 10:
        lines += ["actuation:", "  drive:", "    skill: kinematics.differential.inverse",
                  f"    inputs: {{v: {chosen[-1].name}.u, omega: {with_u[0].name}.u}}"]
    lines.append("outputs:")
    lines += [f"  out{k}: {{from: {b.name}.u}}" for k, b in enumerate(chosen)]
    skills = [b for b in network.behaviours if b.kind == "skill"][:2]
    lines += [f"  {b.name}_{b.outputs[0]}: {{from: {b.name}.{b.outputs[0]}}}" for b in skills]
    files = {f"groups/random_group_{v}.yaml": group_file(v) for v in sorted(variants)}
    files["network.yaml"] = "\n".join(lines) + "\n"
    return dict(sorted(files.items()))


def generate_network(behaviours: int, seed: int, *, groups: bool = False,
                     profile: str = "heavy") -> str:
    """The YAML text of a valid random network (group files: see `write_network`).

    Args:
        behaviours: number of behaviours declared in the network file.
        seed: the random seed.
        groups: also use groups; the text then names files under `groups/` that
            `write_network` writes beside it.
        profile: the expression mix, `heavy` or `typical` (`tests/network_expressions.py`).

    Returns:
        The network file's text.
    """
    return generate_files(behaviours, seed, groups=groups, profile=profile)["network.yaml"]


def write_network(directory: Path | str, behaviours: int, seed: int, *,
                  groups: bool = False, profile: str = "heavy") -> Path:
    """Write a random network (and its group files) into `directory`; return its path.

    >>> import tempfile
    >>> path = write_network(tempfile.mkdtemp(), 5, 2)
    >>> path.name
    'random_5_2.yaml'
    """
    directory = Path(directory)
    files = generate_files(behaviours, seed, groups=groups, profile=profile)
    for relative, text in files.items():
        if relative == "network.yaml":
            continue
        target = directory / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, encoding="utf-8")
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{network_name(behaviours, seed, profile)}.yaml"
    path.write_text(files["network.yaml"], encoding="utf-8")
    return path
