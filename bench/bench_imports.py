"""Import of every example's generated Python controller: time, modules, what loads numpy.

Run `python -m bench.bench_imports [--runs 5] [--examples 05 06]` from the project root. Each
example's network is generated with `ib2c generate --lang python` into a temporary folder; then
every run imports each controller once in a fresh interpreter (`python -c`), the examples
taking turns, so a load phase of the shared machine hits all of them. The child measures its
own import of the module (`time.perf_counter` and `time.process_time` around
`importlib.import_module`, the interpreter's start-up not included) and reports the modules
loaded afterwards: how many, which of the heavy ones (numpy, scipy, z3, pybullet, pymunk,
matplotlib), which `ib2c.library` modules, and which of those import numpy at their top level
(what pulls numpy in; the controller itself imports it when a skill's vector ports are numpy
arrays). Each example's best run (in CPU
time) counts. `--baseline DIR` adds a second contender, the same examples generated and
imported with `PYTHONPATH=DIR` (a package folder `DIR/ib2c` of an older tree, its
`codegen`, `designer`, `library` … linked in as subpackages), interleaved with the current
tree run by run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "scipy", "z3", "pybullet", "pymunk", "matplotlib")

# The child: the import, then what it loaded; a library module "needs numpy" when its source
# imports it at the top level (an import inside a function or under TYPE_CHECKING does not).
_CHILD = """
import importlib, json, re, sys, time
MODULE = sys.argv[1]
wall, cpu = time.perf_counter(), time.process_time()
importlib.import_module(MODULE)
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
library = sorted(n for n in sys.modules if n.startswith("ib2c.library."))
top = re.compile(r"^(import numpy|from numpy)", re.MULTILINE)
def needs(name):
    with open(sys.modules[name].__file__, encoding="utf-8") as source:
        return bool(top.search(source.read()))
own = top.search(open(MODULE + ".py", encoding="utf-8").read())
print(json.dumps({"wall": wall, "cpu": cpu, "modules": len(sys.modules),
                  "heavy": sorted(n for n in HEAVY if n in sys.modules), "library": library,
                  "numpy": ([MODULE] if own else []) + [n for n in library if needs(n)]}))
"""


def _environment(baseline: str | None) -> dict[str, str]:
    environment = dict(os.environ)
    if baseline:
        environment["PYTHONPATH"] = baseline
    return environment


def generate(network: Path, folder: Path, baseline: str | None) -> Path:
    """The generated Python controller of `network`, written into `folder`."""
    folder.mkdir(parents=True)
    # run from the output folder: the project root's `ib2c/` would shadow a baseline's
    subprocess.run([sys.executable, "-m", "ib2c", "generate", str(network), "--lang", "python",
                    "-o", str(folder), "-q"], check=True, cwd=folder,
                   env=_environment(baseline))
    (path,) = folder.glob("*.py")
    return path


def import_once(path: Path, baseline: str | None) -> dict:
    """One fresh interpreter's import of the controller at `path`."""
    code = f"HEAVY = {HEAVY!r}\n" + _CHILD
    done = subprocess.run([sys.executable, "-c", code, path.stem], cwd=path.parent,
                          capture_output=True, text=True, check=True, timeout=120,
                          env=_environment(baseline))
    return json.loads(done.stdout)


def main(argv: list[str] | None = None) -> int:
    """Measure and print one row per example."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--examples", nargs="*", default=None,
                        help="example folder prefixes (default: all)")
    parser.add_argument("--baseline", default=None,
                        help="PYTHONPATH of an older tree to compare with")
    args = parser.parse_args(argv)
    networks = sorted((ROOT / "examples").glob("[0-9]*/network.yaml"))
    if args.examples:
        networks = [n for n in networks if n.parent.name.startswith(tuple(args.examples))]
    trees = [("now", None)] + ([("baseline", args.baseline)] if args.baseline else [])
    with tempfile.TemporaryDirectory() as work:
        paths = {(tree, n.parent.name): generate(n, Path(work) / tree / n.parent.name, where)
                 for tree, where in trees for n in networks}
        best: dict[tuple[str, str], dict] = {}
        for _ in range(args.runs):
            for name in sorted(paths, key=lambda key: (key[1], key[0])):
                row = import_once(paths[name], dict(trees)[name[0]])
                if name not in best or row["cpu"] < best[name]["cpu"]:
                    best[name] = row
    print(f"{'example':24s} {'tree':8s} {'cpu ms':>7s} {'wall ms':>8s} {'modules':>8s}  "
          "heavy  importing numpy")
    for (tree, name), row in sorted(best.items(), key=lambda item: item[0][::-1]):
        print(f"{name:24s} {tree:8s} {row['cpu'] * 1e3:7.1f} {row['wall'] * 1e3:8.1f} "
              f"{row['modules']:8d}  {','.join(row['heavy']) or '-':6s} "
              + (", ".join(m.removeprefix("ib2c.library.") for m in row["numpy"]) or "-"))
    for (tree, name), row in sorted(best.items(), key=lambda item: item[0][::-1]):
        print(f"{name} ({tree}): "
              + ", ".join(m.removeprefix("ib2c.library.") for m in row["library"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
