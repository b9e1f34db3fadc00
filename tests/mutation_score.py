"""The mutation score per module from a mutmut run, net of the mutants triaged as equivalent.

`python -m tests.mutation_score MUTANTS_DIR` reads mutmut's result files (`*.py.meta` under
the mutants folder of `scripts/mutation.sh`) and the table of equivalent mutants in
`tests/README.md` (rows of a mutant name in backquotes and a reason), and prints per module the
mutants, how many were killed (a timeout counts as killed), survived or reached by no test, and
the score: killed over the mutants that are not equivalent. The survivors that are not triaged
are listed, since each is a test still to write or an equivalence still to argue.
"""

from __future__ import annotations

import json
import re
import sys
from collections import Counter
from pathlib import Path

README = Path(__file__).parent / "README.md"
_KILLED = {1, 3, 24, -24, 36, 152, 255}  # a failing test, pytest's internal error, a timeout
_SURVIVED = {0}
_UNREACHED = {5, 33}


def equivalent_mutants(readme: Path = README) -> dict[str, str]:
    """Mutant name → reason, from the rows `| `name` | reason |` of the README."""
    found = {}
    for line in readme.read_text().splitlines():
        match = re.match(r"\|\s*`([\w.]+__mutmut_\d+)`\s*\|\s*(.+?)\s*\|\s*$", line)
        if match:
            found[match.group(1)] = match.group(2)
    return found


def module_of(mutant: str) -> str:
    """The module of a mutant name (functions are `x_NAME`, methods `xǁCLASSǁNAME`).

    >>> module_of("ib2c.designer.intervals.x__ramp__mutmut_3")
    'ib2c.designer.intervals'
    """
    return mutant.split(".x", 1)[0]


def tally(mutants_dir: Path, equivalent: dict[str, str]) -> dict[str, Counter]:
    """Per module: counts of killed, survived, unreached, unchecked and equivalent mutants."""
    counts: dict[str, Counter] = {}
    for meta in sorted(mutants_dir.rglob("*.py.meta")):
        for name, code in json.loads(meta.read_text())["exit_code_by_key"].items():
            module = counts.setdefault(module_of(name), Counter())
            if name in equivalent:
                module["equivalent"] += 1
            elif code in _KILLED:
                module["killed"] += 1
            elif code in _SURVIVED:
                module["survived"] += 1
                module["survivor " + name] += 1
            elif code in _UNREACHED:
                module["unreached"] += 1
                module["survivor " + name] += 1
            elif code is None:
                module["unchecked"] += 1
            else:
                module["other"] += 1
    return counts


def main(argv: list[str]) -> int:
    """Print the table; the exit code is 0 (a score is a measurement, not a gate)."""
    mutants_dir = Path(argv[0] if argv else "mutants")
    counts = tally(mutants_dir, equivalent_mutants())
    print(f"{'module':44} {'mutants':>7} {'killed':>6} {'surv.':>5} {'unreached':>9} "
          f"{'equiv.':>6} {'score':>6}")
    for module, c in sorted(counts.items()):
        decided = c["killed"] + c["survived"] + c["unreached"] + c["other"]
        if not decided:
            continue
        total = decided + c["equivalent"] + c["unchecked"]
        score = 100.0 * c["killed"] / decided
        print(f"{module:44} {total:7} {c['killed']:6} {c['survived']:5} {c['unreached']:9} "
              f"{c['equivalent']:6} {score:5.1f}%")
    for c in counts.values():
        for key in sorted(k for k in c if k.startswith("survivor ")):
            print("  not killed:", key.split(" ", 1)[1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
