"""Unit names a network file declares, checked against the symbols the designer knows.

A unit the designer does not know (`meters`) would silently switch off every unit check it
takes part in, so each is an error with the symbol it most likely means.

>>> unit_problem("m/s^2"), unit_problem("rad/(m·s)"), unit_problem("1")
(None, None, None)
>>> unit_problem("meters")
('unknown unit `meters`', 'write `m`: units are SI symbols (m, s, rad, kg, …)')
>>> unit_problem("m/sec")
('unknown unit `sec` in `m/sec`', 'write `s`: units are SI symbols (m, s, rad, kg, …)')
"""

from __future__ import annotations

import difflib
import re

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.language import NetworkSpec
from ib2c.designer.loader import locate
from ib2c.designer.yaml_source import YamlDocument

# SI base and derived symbols, and the few others the library's signatures use.
SYMBOLS = frozenset({
    "m", "s", "kg", "g", "A", "K", "mol", "cd", "rad", "sr", "Hz", "N", "Pa", "J", "W", "C",
    "V", "F", "ohm", "Ω", "S", "Wb", "T", "H", "degC", "lx", "lm", "deg", "min", "h",
    "mm", "cm", "km", "ms", "us", "mA", "mV", "kW", "1", "px", "ticks", "bit", "B",
})
WORDS = {
    "meter": "m", "meters": "m", "metre": "m", "metres": "m", "sec": "s", "second": "s",
    "seconds": "s", "secs": "s", "radian": "rad", "radians": "rad", "degree": "deg",
    "degrees": "deg", "kilogram": "kg", "kilograms": "kg", "newton": "N", "newtons": "N",
    "hertz": "Hz", "volt": "V", "volts": "V", "ampere": "A", "amps": "A", "tesla": "T",
    "mps": "m/s", "rps": "rad/s", "percent": "1", "none": "1", "unitless": "1",
}
_TOKEN = re.compile(r"[A-Za-zΩ]+")
_HINT = "units are SI symbols (m, s, rad, kg, …)"


def unit_problem(text: str) -> tuple[str, str] | None:
    """(message, hint) when `text` names a unit the designer does not know, else None."""
    if text.strip() in ("", "1", "-"):
        return None
    for word in _TOKEN.findall(text):
        if word in SYMBOLS:
            continue
        where = f"unknown unit `{word}`" + (f" in `{text}`" if word != text.strip() else "")
        meant = WORDS.get(word.lower()) or next(iter(difflib.get_close_matches(
            word, sorted(SYMBOLS), n=1, cutoff=0.75)), None)
        return where, (f"write `{meant}`: " if meant else "") + _HINT
    return None


def unit_diagnostics(spec: NetworkSpec, document: YamlDocument) -> list[Diagnostic]:
    """An E217 at every unit of `spec`'s inputs, outputs and params that is not known."""
    places: list[tuple[tuple, str | None]] = []
    places += [(("inputs", name, "unit"), s.unit) for name, s in spec.inputs.items()]
    places += [(("outputs", name, "unit"), s.unit) for name, s in spec.outputs.items()]
    places += [(("params", name, "unit"), s.unit) for name, s in spec.params.items()]
    for behaviour_name, behaviour in spec.behaviours.items():
        places += [(("behaviours", behaviour_name, "params", name, "unit"), s.unit)
                   for name, s in (behaviour.params or {}).items()]
    found = []
    for where, unit in places:
        problem = None if unit is None else unit_problem(unit)
        if problem is not None:
            found.append(locate(document.root, where).diagnostic(
                "E217", problem[0], hint=problem[1]))
    return found
