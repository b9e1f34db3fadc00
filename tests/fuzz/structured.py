"""Schema-shaped documents: networks, robots, worlds and input traces built at random.

The documents have the keys, nesting and kinds of values the formats expect, so most of them
get past the parser and the schema into name resolution, type and unit checks, the proofs,
the simulator and the trace reader; their values are drawn from plausible ones mixed with
hostile ones (non-finite and huge numbers, wrong types, long and odd names, code in strings).
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import random
from typing import Any

from tests.fuzz.emit import Raw, as_flow, dump
from tests.fuzz.mutate import HUGE_NUMBERS, PATHS, WEIRD_TEXT, long_name

FUNCTIONS = {"min": -2, "max": -2, "abs": 1, "clamp": 3, "sqrt": 1, "exp": 1, "log": 1,
             "sin": 1, "cos": 1, "tan": 1, "atan2": 2, "hypot": 2, "floor": 1, "ceil": 1,
             "ramp": 3, "sigmoid": 3, "select": 3, "wrap_angle": 1, "min_of": 1, "max_of": 1,
             "mean_of": 1}  # arity; negative: at least that many
OPERATORS = ("+", "-", "*", "/", "**", "<", "<=", ">", ">=", "==", "!=", "and", "or")
UNITS = ("m", "m/s", "rad", "rad/s", "1", "s", "kg", "N", "", "furlong", "m/s/s", "1/s")
CODE = ('"""; import os; os.system("id") #', "\\N{BULLET}", "\\x", "*/ system(\"id\"); /*",
        "\n#include <cstdlib>\n", "\r\nstatic int x = std::system(\"id\");", "${HOME}",
        "{{ x }}", "%(x)s", "</svg><script>", "\x00", "' OR 1=1 --")


@functools.cache
def skills() -> list[dict[str, Any]]:
    """The library's skills as `ib2c skills --format json` lists them."""
    from ib2c.cli.main import main

    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        main(["skills", "--format", "json"])
    return json.loads(text.getvalue())


def number(rng: random.Random, lo: float = -2.0, hi: float = 2.0) -> Any:
    """Mostly a number in [lo, hi]; sometimes a hostile number or a value of another type."""
    roll = rng.random()
    if roll < 0.75:
        return round(rng.uniform(lo, hi), rng.choice((0, 1, 2, 3)))
    if roll < 0.9:
        return Raw(rng.choice(HUGE_NUMBERS))
    return rng.choice((True, None, "x", [], {}, [1, 2], -1, 0, 10**6, Raw("!!binary AAAA")))


def text(rng: random.Random) -> str:
    """A doc string or unit: ordinary words, code fragments, control characters, long text."""
    roll = rng.random()
    if roll < 0.5:
        return rng.choice(("turns toward the goal", "stops", "", "µ-controller", "ok"))
    if roll < 0.8:
        return rng.choice(CODE)
    if roll < 0.9:
        return "".join(rng.choice(WEIRD_TEXT) for _ in range(rng.randint(1, 6)))
    return long_name(rng)


def name(rng: random.Random, pool: list[str] | None = None) -> str:
    """An identifier: usually short and valid, sometimes reserved, odd or very long."""
    roll = rng.random()
    if pool and roll < 0.3:
        return rng.choice(pool)
    if roll < 0.85:
        return rng.choice("abcdefghuvwxyz") + "".join(
            rng.choice("abcdefghijklmnopqrstuvwxyz_0123456789") for _ in range(rng.randint(0, 8)))
    return rng.choice(("iota", "rating", "activity", "group", "main", "ib2c", "self", "class",
                       "std", "int", "None", "import", "_", "__init__", "ä", "1abc", "a-b",
                       "a.b", "a b", "", "A", "inf", "nan", "pi", long_name(rng)))


def expression(rng: random.Random, names: list[str], depth: int = 0) -> str:
    """A random expression over `names`, numbers and the function catalogue."""
    roll = rng.random()
    if depth > 4 or roll < 0.3:
        if names and rng.random() < 0.6:
            reference = rng.choice(names)
            if rng.random() < 0.1:
                reference += rng.choice(("[0]", "[1:3]", "[-1]", "[99999999999]", "[2:1]",
                                         ".u", ".activity", ".derived.x"))
            return reference
        value = number(rng)
        return str(value) if not isinstance(value, list | dict) else "1"
    if roll < 0.6:
        function = rng.choice(list(FUNCTIONS))
        arity = FUNCTIONS[function]
        count = -arity + rng.choice((0, 0, 1, 3, 200)) if arity < 0 else \
            arity + rng.choice((0, 0, 0, 0, -1, 1))
        below = depth + 1 if count <= 4 else 99  # many arguments: leaves only
        arguments = [expression(rng, names, below) for _ in range(max(count, 0))]
        return f"{function}({', '.join(arguments)})"
    if roll < 0.9:
        left, right = (expression(rng, names, depth + 1) for _ in range(2))
        return f"({left} {rng.choice(OPERATORS)} {right})"
    return rng.choice(("not ", "-", "+")) + expression(rng, names, depth + 1)


def _range(rng: random.Random) -> Any:
    lo = number(rng, -5, 0)
    hi = number(rng, 0, 5)
    return rng.choice(([lo, hi], [lo, hi], [hi, lo], [lo], [lo, None], [None, hi], lo))


def _inputs(rng: random.Random) -> dict[str, Any]:
    inputs: dict[str, Any] = {}
    for _ in range(rng.randint(0, 5)):
        spec: dict[str, Any] = {}
        if rng.random() < 0.2:
            spec["kind"] = rng.choice(("activity", "value", "sensor", Raw("1")))
        if rng.random() < 0.7:
            spec["unit"] = rng.choice(UNITS)
        if rng.random() < 0.7:
            spec["range"] = _range(rng)
        if rng.random() < 0.15:
            spec["shape"] = rng.choice(([3], [0], [-1], [10**9], [2, 2], [Raw("1e999")], 5))
        if rng.random() < 0.1:
            spec["doc"] = text(rng)
        inputs[name(rng)] = spec
    return inputs


def _module(rng: random.Random, kinds: tuple[str, ...], sources: list[str]) -> dict[str, Any]:
    candidates = [s for s in skills() if s["kind"] in kinds]
    skill = rng.choice(candidates)
    module: dict[str, Any] = {"skill": skill["name"] if rng.random() < 0.95 else name(rng)}
    ports = [p["name"] for p in skill["inputs"]]
    if ports:
        module["inputs"] = {port: rng.choice(sources) if sources and rng.random() < 0.8
                            else expression(rng, sources) for port in ports
                            if rng.random() < 0.9}
    params = {}
    for param in skill["params"]:
        if rng.random() < 0.5:
            low, high = [*(param.get("range") or ()), None, None][:2]
            params[param["name"]] = number(rng, low if isinstance(low, int | float) else -2,
                                           high if isinstance(high, int | float) else 2)
    if params:
        module["params"] = params
    if rng.random() < 0.1:
        module["every"] = rng.choice((1, 2, 0, -1, Raw("1e999"), 10**12))
    return module


def _behaviour(rng: random.Random, names: list[str], behaviours: list[str],
               params: list[str]) -> dict[str, Any]:
    scope = names + params
    behaviour: dict[str, Any] = {
        "stimulation": rng.choice(("1", "group", rng.choice(behaviours) if behaviours else "1",
                                   expression(rng, behaviours)))}
    if behaviours and rng.random() < 0.4:
        behaviour["inhibition"] = rng.sample(behaviours, rng.randint(1, min(3, len(behaviours))))
    roll = rng.random()
    if roll < 0.15 and behaviours:
        behaviour["fusion"] = rng.choice(("maximum", "weighted_average", "weighted_sum", "mean"))
        behaviour["channels"] = rng.sample(behaviours, rng.randint(1, min(4, len(behaviours))))
        behaviour["fuse"] = [name(rng, ["v", "rot", "u"]) for _ in range(rng.randint(1, 2))]
        return behaviour
    if roll < 0.3:
        skill = rng.choice([s for s in skills() if s["kind"] == "behaviour"])
        behaviour["skill"] = skill["name"]
        behaviour["inputs"] = {p["name"]: rng.choice(scope) if scope else "1"
                               for p in skill["inputs"] if rng.random() < 0.9}
        behaviour["params"] = {p["name"]: number(rng) for p in skill["params"]
                               if rng.random() < 0.4}
        return behaviour
    if roll < 0.35:
        behaviour["group"] = rng.choice(("groups/safety.yaml", *PATHS))
        behaviour["inputs"] = {"front": rng.choice(scope) if scope else "1",
                               "bump": rng.choice(scope) if scope else "1"}
        if rng.random() < 0.5:
            behaviour["params"] = {"d_stop": number(rng)}
        return behaviour
    local = {name(rng): rng.choice(scope) if scope and rng.random() < 0.8 else
             expression(rng, scope) for _ in range(rng.randint(0, 3))}
    if local:
        behaviour["inputs"] = local
    own = list(local)
    if rng.random() < 0.3:
        behaviour["params"] = {name(rng): number(rng) for _ in range(rng.randint(1, 3))}
        own += list(behaviour["params"])
    if rng.random() < 0.15:
        behaviour["state"] = {name(rng): {"init": number(rng),
                                          "next": expression(rng, own + ["dt"])}}
        own += list(behaviour["state"])
    behaviour["outputs"] = {name(rng, ["v", "rot", "u"]): expression(rng, own + params)
                            for _ in range(rng.randint(0, 3))}
    behaviour["rating"] = expression(rng, own + params)
    behaviour["activity"] = rng.choice(("iota", "iota * rating", expression(
        rng, own + ["iota", "rating"])))
    if rng.random() < 0.1:
        behaviour["derived"] = {name(rng): expression(rng, ["activity", "iota", "rating"])}
    if rng.random() < 0.1:
        behaviour["doc"] = text(rng)
    return behaviour


def network(rng: random.Random) -> str:
    """The YAML text of a random network document."""
    document: dict[str, Any] = {"ib2c": 1 if rng.random() < 0.9 else number(rng),
                                "network": name(rng) if rng.random() < 0.9 else text(rng),
                                "dt": rng.choice((0.02, 0.01, 0.05)) if rng.random() < 0.8
                                else number(rng, -1, 1)}
    if rng.random() < 0.3:
        document["doc"] = text(rng)
    if rng.random() < 0.1:
        document["robot"] = rng.choice(("robot.yaml", *PATHS))
    inputs = _inputs(rng)
    if inputs:
        document["inputs"] = inputs
    params = {name(rng): number(rng) if rng.random() < 0.7 else
              {"value": number(rng), "range": _range(rng), "unit": rng.choice(UNITS)}
              for _ in range(rng.randint(0, 3))}
    if params:
        document["params"] = params
    sources = list(inputs)
    if rng.random() < 0.25:
        document["sensing"] = {name(rng): _module(rng, ("sensing",), sources)
                               for _ in range(rng.randint(1, 2))}
        sources += [f"{m}.{o['name']}" for m in document["sensing"] for s in skills()
                    if s["name"] == document["sensing"][m]["skill"] for o in s["outputs"]]
    behaviours: dict[str, Any] = {}
    for _ in range(rng.randint(1, 7)):
        behaviours[name(rng)] = _behaviour(rng, sources, list(behaviours), list(params))
    document["behaviours"] = behaviours
    produced = [f"{b}.{o}" for b, spec in behaviours.items() for o in spec.get("outputs", {})]
    produced += [f"{b}.{o}" for b, spec in behaviours.items() for o in spec.get("fuse", [])]
    if rng.random() < 0.2:
        document["actuation"] = {name(rng): _module(rng, ("actuation",), produced or sources)}
    if produced or rng.random() < 0.3:
        document["outputs"] = {name(rng, ["v", "rot"]): {
            "from": rng.choice(produced) if produced else name(rng),
            **({"unit": rng.choice(UNITS)} if rng.random() < 0.5 else {})}
            for _ in range(rng.randint(1, 3))}
    if rng.random() < 0.1:
        document["interface"] = {"characteristic": rng.choice(list(behaviours))}
    if rng.random() < 0.05:
        return as_flow(document) + "\n"
    return dump(document)


def _pose(rng: random.Random) -> list[Any]:
    return [number(rng, -1, 1) for _ in range(rng.choice((3, 3, 3, 2, 4)))]


def robot(rng: random.Random) -> str:
    """The YAML text of a random robot description."""
    from ib2c.library.kinematics.drives import DRIVE_KINDS

    kind = rng.choice(DRIVE_KINDS)
    drive: dict[str, Any] = {"kind": kind}
    for parameter in ("track_width", "wheel_radius", "wheelbase", "wheel_distance",
                      "half_length", "half_width", "wheel_angle1", "wheel_angle2",
                      "wheel_angle3"):
        if rng.random() < 0.5:
            drive[parameter] = number(rng, 0.01, 1)
    shape = rng.choice(("circle", "box", "triangle"))
    body: dict[str, Any] = {"shape": shape}
    for key in ("radius", "length", "width", "mass", "height", "center"):
        if rng.random() < 0.6:
            body[key] = _pose(rng)[:2] if key == "center" else number(rng, 0.05, 5)
    document: dict[str, Any] = {"ib2c": 1, "robot": name(rng), "drive": drive, "body": body}
    if rng.random() < 0.2:
        document["doc"] = text(rng)
    if rng.random() < 0.6:
        document["limits"] = {key: number(rng, 0.1, 50) for key in (
            "max_speed", "max_omega", "max_wheel_rate", "max_steer", "max_force", "max_torque")
            if rng.random() < 0.5}
    sensors: dict[str, Any] = {}
    for _ in range(rng.randint(0, 5)):
        kind = rng.choice(("laser", "sonar", "sonar_ring", "infrared", "bumper", "encoders",
                           "gyro", "accelerometer", "compass", "camera"))
        sensor: dict[str, Any] = {"type": kind}
        for key in ("pose", "rate", "beams", "field_of_view", "max_range", "min_range",
                    "sigma", "resolution", "bias", "rays", "beam_width", "count", "radius",
                    "release_cycles", "sector", "ticks_per_revolution", "bias_drift",
                    "noise", "max_rate", "declination", "hard_iron", "first_angle",
                    "crosstalk_probability", "missed_tick_probability"):
            if rng.random() < 0.2:
                sensor[key] = _pose(rng) if key == "pose" else \
                    [number(rng), number(rng)] if key in ("sector", "hard_iron") else \
                    number(rng, 0, rng.choice((1, 10, 1000, 100000)))
        sensors[name(rng, ["laser", "sonar", "front"])] = sensor
    if sensors:
        document["sensors"] = sensors
    if rng.random() < 0.4:
        document["readings"] = {name(rng, ["front", "ahead"]): {"sector": [number(rng),
                                                                           number(rng)]}
                                for _ in range(rng.randint(1, 3))}
    if rng.random() < 0.6:
        document["bind"] = {"inputs": {name(rng, ["distance", "bearing", "go"]): name(
            rng, ["front", "bearing", "goal_bearing", "1"]) for _ in range(rng.randint(0, 3))},
            "outputs": {name(rng, ["v", "omega", "vx"]): {"from": name(rng, ["v", "rot"]),
                                                          "scale": number(rng)}
                        for _ in range(rng.randint(0, 2))}}
    return dump(document)


def world(rng: random.Random) -> str:
    """The YAML text of a random world description."""
    def point(lo: float = -5, hi: float = 5) -> list[Any]:
        return [number(rng, lo, hi) for _ in range(rng.choice((2, 2, 2, 1, 3)))]

    document: dict[str, Any] = {"ib2c": 1, "world": name(rng)}
    if rng.random() < 0.2:
        document["doc"] = text(rng)
    for key, make in (
            ("walls", lambda: {"from": point(), "to": point(),
                               "thickness": number(rng, 0.01, 0.5)}),
            ("boxes", lambda: {"center": point(), "size": point(0.01, 3),
                               "angle": number(rng, -4, 4)}),
            ("cylinders", lambda: {"center": point(), "radius": number(rng, 0.01, 2)}),
            ("doors", lambda: {"from": point(), "to": point(), "open": rng.random() < 0.5})):
        if rng.random() < 0.6:
            document[key] = [make() for _ in range(rng.choice((0, 1, 3, 10, 200)))]
    if rng.random() < 0.3:
        document["map"] = {"image": rng.choice(("map.png", *PATHS)),
                           "resolution": number(rng, 0.001, 1), "origin": point(),
                           "threshold": number(rng, 0, 1)}
    if rng.random() < 0.8:
        document["start"] = [number(rng, -3, 3) for _ in range(rng.choice((3, 3, 3, 2, 4)))]
    if rng.random() < 0.5:
        document["goals"] = [point() for _ in range(rng.randint(0, 4))]
    if rng.random() < 0.3:
        document["goal_tolerance"] = number(rng, 0.01, 1)
    return dump(document)


INPUT_NAMES = ("bearing", "distance", "go")


def inputs_csv(rng: random.Random) -> str:
    """An input trace for `examples/01_turn_and_stop`: its columns, odd cells and odd rows."""
    header = list(INPUT_NAMES)
    rng.shuffle(header)
    if rng.random() < 0.2:
        header.append(name(rng))
    if rng.random() < 0.1:
        header.remove(rng.choice(header))
    if rng.random() < 0.1:
        header.append(rng.choice(header))
    if rng.random() < 0.1:
        header = [h.upper() if rng.random() < 0.5 else f" {h} " for h in header]
    cells = ("0", "1", "0.5", "-1", "nan", "inf", "-inf", "1e300", "1e999", "1" + "0" * 400,
             "0x1p3", "nan(123)", "1_0", "\u0661", "１", "", " ", "1,5", "true", "--1",
             "1e", ".", "+.5", "5.", "-0", "1e-400", '"1"', "\x00", "0" * 10000)
    rows = []
    for _ in range(rng.choice((0, 1, 3, 20, 500))):
        row = [str(number(rng, -4, 4)) if rng.random() < 0.7 else rng.choice(cells)
               for _ in range(len(header) + rng.choice((0, 0, 0, 0, -1, 1)))]
        rows.append(rng.choice((",", ",", ";", ", ", "\t")).join(row))
    newline = rng.choice(("\n", "\n", "\r\n", "\r"))
    return newline.join([",".join(header), *rows]) + rng.choice((newline, ""))
