"""Identifiers for generated code: valid in Python and C++ whatever the network calls things.

Network names may be any identifier the YAML language allows, including words that are
reserved in a target language (`class`, `int`, `not`), names the generated code itself uses
(`step`, `self`, `std`, `T`) and names that C++ reserves for the implementation (`__x`, `_X`).
One `Namer` turns signal keys into identifiers that are valid in both languages, so the
Python and C++ controllers name the same value alike, and keeps them unique.

>>> namer = Namer()
>>> namer.name("class.activity"), namer.name("int"), namer.name("a__b"), namer.name("a.b")
('class_activity', 'int_', 'a_b', 'a_b_2')
>>> namer.name("int")
'int_'
"""

from __future__ import annotations

import keyword
import re
import sys

PYTHON_RESERVED = frozenset(keyword.kwlist) | frozenset(keyword.softkwlist) | frozenset({
    "self", "cls", "float", "int", "len", "min", "max", "abs", "range", "list", "tuple", "dict",
    "print", "object", "super", "property", "staticmethod", "sys", "csv", "math", "main",
    "inputs", "outputs", "values", "cycle", "row", "signals", "params", "reset", "step",
    "step_values", "set_param", "monitor", "Controller", "version",
})
CPP_RESERVED = frozenset({
    "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break",
    "case", "catch", "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept",
    "const", "consteval", "constexpr", "constinit", "const_cast", "continue", "co_await",
    "co_return", "co_yield", "decltype", "default", "delete", "do", "double", "dynamic_cast",
    "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto",
    "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
    "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
    "reinterpret_cast", "requires", "return", "short", "signed", "sizeof", "static",
    "static_assert", "static_cast", "struct", "switch", "template", "this", "thread_local",
    "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using",
    "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq", "final", "override",
    "import", "module",
    # C's only keyword without a leading underscore that C++ lacks (the C ABI header is C).
    "restrict",
    # Names of the generated code and its runtime, and common macros.
    "std", "ib2c", "T", "Inputs", "Outputs", "Params", "Signals", "State", "Hoisted",
    "Controller", "size_t", "uint64_t", "main", "NULL", "EOF", "assert", "errno", "stdin",
    "stdout", "stderr", "NAN", "INFINITY", "isnan", "isinf",
})
RESERVED = PYTHON_RESERVED | CPP_RESERVED
"""Words no generated identifier may be."""

# A generated Python module must not shadow what it (or its user) imports: the standard
# library, the packages the controller needs, keywords (no `import class`).
_PYTHON_TAKEN = (frozenset(sys.stdlib_module_names) | frozenset(keyword.kwlist)
                 | frozenset(keyword.softkwlist)
                 | frozenset({"ib2c", "numpy", "scipy", "yaml", "jinja2", "pydantic"}))
# The C++ folder's fixed files; compared case-blind for case-insensitive file systems.
_CPP_TAKEN = frozenset({"main", "cmakelists", "readme"})


def python_file_base(network: str) -> str:
    """The generated Python module's file name without `.py`.

    >>> python_file_base("patrol"), python_file_base("ib2c"), python_file_base("csv")
    ('patrol', 'ib2c_network', 'csv_network')
    """
    return f"{network}_network" if network in _PYTHON_TAKEN else network


def cpp_file_base(network: str) -> str:
    """The base of the generated C++ files (`BASE.hpp`, `BASE_c.h`, `BASE.cpp`).

    >>> cpp_file_base("patrol"), cpp_file_base("main"), cpp_file_base("README")
    ('patrol', 'main_network', 'README_network')
    """
    return f"{network}_network" if network.lower() in _CPP_TAKEN else network


_NOT_WORD = re.compile(r"[^A-Za-z0-9]+")


def sanitise(text: str) -> str:
    """A word of letters, digits and single inner underscores that starts with a letter.

    Double and leading underscores are avoided because C++ reserves them and Python mangles
    `__name` inside classes.

    >>> sanitise("safety.halt.derived.slow"), sanitise("_x__y_"), sanitise("9")
    ('safety_halt_derived_slow', 'x_y', 'v9')
    """
    word = _NOT_WORD.sub("_", text.replace("_", " ")).strip("_")
    word = "_".join(part for part in word.split("_") if part)
    if not word or not word[0].isalpha():
        word = "v" + word
    return word


class Namer:
    """Assigns each key one identifier, unique among all identifiers this namer gave out.

    Args:
        reserved: words to avoid besides `RESERVED` (e.g. the target's helper names).

    Names are given in the order keys are first asked for, so a deterministic walk over the
    IR gives deterministic names.
    """

    def __init__(self, reserved: frozenset[str] = frozenset()) -> None:
        self.reserved = RESERVED | reserved
        self.names: dict[str, str] = {}
        self.used: set[str] = set()

    def name(self, key: str) -> str:
        """The identifier of `key`, created on first use.

        >>> Namer().name("std")
        'std_'
        """
        found = self.names.get(key)
        if found is not None:
            return found
        base = sanitise(key)
        if base in self.reserved:
            base += "_"
        candidate = base
        counter = 2
        while candidate in self.used or candidate in self.reserved:
            candidate = f"{base.rstrip('_')}_{counter}"
            counter += 1
        self.names[key] = candidate
        self.used.add(candidate)
        return candidate

    def fresh(self, hint: str) -> str:
        """A new identifier for a helper value no key names (a buffer, a skill object).

        >>> namer = Namer()
        >>> namer.fresh("buffer"), namer.fresh("buffer")
        ('buffer', 'buffer_2')
        """
        key = f"\0fresh:{hint}:{len(self.names)}"
        base = sanitise(hint)
        candidate = base
        counter = 2
        while candidate in self.used or candidate in self.reserved:
            candidate = f"{base}_{counter}"
            counter += 1
        self.names[key] = candidate
        self.used.add(candidate)
        return candidate
