"""The stream of fuzz inputs: which generator, which target, how often.

`case_at(seed, index)` is one input, the same for the same seed and index. Cheap inputs
(mutated networks, random bytes) dominate; inputs that run the simulator or the proofs are
rarer, since each costs tens of milliseconds.
"""

from __future__ import annotations

import functools
import random
from collections.abc import Callable
from pathlib import Path

from tests.fuzz import noise, structured
from tests.fuzz.case import Case
from tests.fuzz.mutate import mutate
from tests.fuzz.targets import EXAMPLES, FIXTURES, TARGETS


def _read(paths: list[Path]) -> tuple[bytes, ...]:
    return tuple(p.read_bytes() for p in sorted(paths))


@functools.cache
def seeds(target: str) -> tuple[bytes, ...]:
    """The seed files a target's mutations start from."""
    if target in ("check", "generate"):
        return _read([*FIXTURES.glob("*.yaml"), *FIXTURES.glob("groups/*.yaml"),
                      *EXAMPLES.glob("*/network.yaml")])
    if target == "robot":
        return _read([*EXAMPLES.glob("robots/*.yaml"), *EXAMPLES.glob("*/robot.yaml")])
    if target == "world":
        return _read(list(EXAMPLES.glob("worlds/*.yaml")))
    rng = random.Random(0)
    return tuple(structured.inputs_csv(rng).encode() for _ in range(4)) + (
        b"bearing,distance,go\n0.5,1.0,1\n-0.2,0.3,1\n3.0,4.0,0\n",)


CHECK_FLAGS = ((), (), (), ("--format", "json"), ("--format", "sarif"), ("--no-warnings",),
               ("--allow-outside",), ("--proofs",))
GENERATE_FLAGS = ((), (), ("--lang", "cpp"), ("--lang", "cpp", "--serial"))


def _mutated(target: str) -> Callable[[random.Random], Case]:
    def make(rng: random.Random) -> Case:
        pool = seeds(target)
        data = mutate(rng, rng.choice(pool), list(pool))
        files = {TARGETS[target].main_file: data}
        if target == "check" and rng.random() < 0.05:
            group = (FIXTURES / "groups" / "safety.yaml").read_bytes()
            files["groups/safety.yaml"] = mutate(rng, group, list(pool))
        return Case(target, f"mutate.{target}", files, _flags(rng, target))
    return make


SIM_VALUES = ("nan", "inf", "-1", "1e300", "", "0", "1e-300", "99999999999999999999999",
              "a" * 300, "\x1b[2J", "-0", "0x10", "1_0")


def _sim_flags(rng: random.Random) -> tuple[str, ...]:
    """Hostile values for the flags of `ib2c sim` other than the run length."""
    value = rng.choice(SIM_VALUES)
    return rng.choice((
        ("--start", ",".join(rng.choice((value, "0", "1")) for _ in range(rng.choice((3, 2))))),
        ("--seed", value), ("--max-collisions", value), ("--estimate", value),
        ("--bind", f"{rng.choice(('distance', 'go', 'omega', 'vx', 'zzz', ''))}={value}"),
        ("--bind", f"omega=rot*{value}"), ("--until-goals",), ("--backend", "pybullet")))


def _flags(rng: random.Random, target: str) -> tuple[str, ...]:
    if target == "check":
        return rng.choice(CHECK_FLAGS)
    if target == "generate":
        return rng.choice(GENERATE_FLAGS)
    if target in ("robot", "world") and rng.random() < 0.15:
        return _sim_flags(rng)
    return ()


def _structured(target: str, make_text: Callable[[random.Random], str]
                ) -> Callable[[random.Random], Case]:
    def make(rng: random.Random) -> Case:
        data = make_text(rng).encode("utf-8", "surrogatepass")
        return Case(target, f"structured.{target}", {TARGETS[target].main_file: data},
                    _flags(rng, target))
    return make


def _noise(target: str, make_bytes: Callable[[random.Random], bytes], label: str
           ) -> Callable[[random.Random], Case]:
    def make(rng: random.Random) -> Case:
        return Case(target, f"{label}.{target}", {TARGETS[target].main_file: make_bytes(rng)},
                    _flags(rng, target))
    return make


# (weight, generator): about half mutations, a third structured, the rest noise.
GENERATORS: tuple[tuple[float, Callable[[random.Random], Case]], ...] = (
    (30, _mutated("check")),
    (6, _mutated("robot")),
    (6, _mutated("world")),
    (4, _mutated("trace")),
    (8, _mutated("generate")),
    (20, _structured("check", structured.network)),
    (5, _structured("robot", structured.robot)),
    (5, _structured("world", structured.world)),
    (5, _structured("trace", structured.inputs_csv)),
    (6, _structured("generate", structured.network)),
    (7, _noise("check", noise.random_bytes, "noise.bytes")),
    (5, _noise("check", noise.random_text, "noise.text")),
    (5, _noise("check", noise.token_soup, "noise.tokens")),
    (1, _noise("robot", noise.token_soup, "noise.tokens")),
    (1, _noise("world", noise.token_soup, "noise.tokens")),
    (1, _noise("trace", noise.random_bytes, "noise.bytes")),
)


def warm_up() -> None:
    """Fill the generators' caches (seed files, the skill list) before workers are forked."""
    for target in TARGETS:
        seeds(target)
    structured.skills()


WEIGHTS = tuple(weight for weight, _ in GENERATORS)


def case_at(seed: int, index: int) -> Case:
    """Input number `index` of the stream drawn with `seed`; it depends on nothing else."""
    rng = random.Random(f"{seed}:{index}")
    _, make = rng.choices(GENERATORS, WEIGHTS)[0]
    return make(rng)
