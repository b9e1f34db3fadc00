"""The compiled C++ controller of a network, run in the simulation loop through its C ABI.

`CompiledController(ir)` renders the network's C++ controller (`ib2c.codegen`), compiles it
once into a shared library in a cache folder (`controller_cache()`), loads it with ctypes and
offers what
`ib2c.runtime.simulation.Simulation` asks of a controller, as the generated Python controller
does: `input_names`, `input_shapes`, `output_names`, `reset`, `set_param`, `step_values`,
`outputs`, `row` and `signal` — software in the loop. Besides the generated C ABI (`BASE_c.h`)
the library holds one more function, `PREFIX_sil_signals`, compiled from the generated C++
header: every signal of the last cycle (`Controller::signals()`), which the pose estimates
read. A network that builds maps or plans (whose images the Python skills give) cannot run
compiled in the loop.

The folder is named by a hash of what the generated files are a function of — the IR (its
`repr`, which names every source file's sha256), ib2c's version and the size and modification
time of every source of the code generator, its templates, the C++ headers, the designer and
the skill library — with the flags and the compiler, so a cached library is found without
rendering the C++ (a third of a second for the flagship) or importing the code generator;
only a miss renders. The build keeps beside the library where each signal sits in
`PREFIX_sil_signals`'s copy (`LAYOUT`), which a hit reads instead of planning the code again.
"""

from __future__ import annotations

import ctypes
import hashlib
import json
import os
import shutil
import subprocess
from importlib.util import find_spec
from pathlib import Path

import numpy as np

from ib2c.codegen.abi import ABI_VERSION
from ib2c.codegen.naming import RESERVED, cpp_file_base, sanitise
from ib2c.designer.check_cache import cache_folder, code_fingerprint
from ib2c.designer.ir import ModuleIR, NetworkIR, SkillBehaviour

FLAGS = ("-std=c++17", "-O2", "-ffp-contract=off", "-fPIC")
SHIM = "sil_signals.cpp"
LIBRARY = "controller.so"
LAYOUT = "signals.json"


class CompilerMissing(RuntimeError):
    """No C++ compiler to build the controller with."""


class NotCompilable(RuntimeError):
    """The network cannot run compiled in the loop (or its build failed)."""


def compiler() -> str | None:
    """The C++ compiler's path (`CXX`, else g++, else c++), or None when there is none."""
    names = [os.environ["CXX"]] if os.environ.get("CXX") else ["g++", "c++"]
    return next((found for found in map(shutil.which, names) if found), None)


def controller_cache() -> Path:
    """The folder of compiled controllers (each in `controllers/NETWORK-HASH/` there).

    `IB2C_CACHE`, else `XDG_CACHE_HOME/ib2c`, else `~/.cache/ib2c` (`cache_folder()`).
    """
    return cache_folder()


def map_skills(ir: NetworkIR) -> list[str]:
    """The nodes of `ir` whose skills build maps or plan paths (not offered compiled).

    From the IR when the build noted them (`NetworkIR.snapshots`): the library's skill
    modules are not imported for it.
    """
    if ir.snapshots is not None:
        return list(ir.snapshots)
    from ib2c.library import registry

    return [n.name for n in ir.nodes if isinstance(n, ModuleIR | SkillBehaviour)
            and registry.takes_snapshots(n.skill)]


def generator_fingerprint() -> str:
    """What the generated C++ depends on besides the IR, as text (the module docstring).

    The designer and the library (`code_fingerprint()`), then every file of the code generator
    and its templates, of the C++ headers it copies, this module (the shim) and jinja2's.
    """
    import ib2c.codegen
    import ib2c.library
    import ib2c.runtime

    parts = [code_fingerprint()]
    roots = [Path(ib2c.codegen.__file__).parent, Path(ib2c.runtime.__file__).parent / "cpp",
             Path(ib2c.library.__file__).parent / "cpp"]
    files = [path for root in roots for path in sorted(root.rglob("*"))
             if path.is_file() and "__pycache__" not in path.parts]
    jinja = find_spec("jinja2")
    files += [Path(__file__)] + ([Path(jinja.origin)] if jinja and jinja.origin else [])
    for path in files:
        status = path.stat()
        parts.append(f"{path.name}:{status.st_size}:{status.st_mtime_ns}")
    return "\n".join(parts)


class ControllerBuild:
    """Where the compiled controller of `ir` lives, and whether it is built already.

    Args:
        ir: the network.
        cache: the cache folder (default `controller_cache()`).
    """

    def __init__(self, ir: NetworkIR, cache: Path | None = None) -> None:
        self.ir = ir
        # The names `ib2c.codegen.cpp_target` gives, without building its model a second time.
        base = sanitise(ir.name)
        self.prefix = f"ib2c_{base}"
        self.namespace = base + "_" if base in RESERVED else base
        self.file_base = cpp_file_base(ir.name)
        self.compiler = compiler()
        digest = hashlib.sha256(repr((repr(ir), generator_fingerprint(), FLAGS, self.compiler))
                                .encode()).hexdigest()[:16]
        self.folder = (cache or controller_cache()) / "controllers" / f"{ir.name}-{digest}"
        self.library = self.folder / LIBRARY
        self._files: dict[str, str] | None = None
        layout = self._cached_layout()
        if layout is None:
            # A miss renders now: a network the generator refuses is refused before any build.
            layout = self._layout()
        self.elements, self.signals = layout

    def generated_files(self) -> dict[str, str]:
        """The generated files, relative path → text (rendered on first use).

        Raises:
            NotCompilable: the network has a skill without a C++ counterpart.
        """
        if self._files is None:
            from ib2c.codegen.errors import CodegenError
            from ib2c.codegen.writer import render

            try:
                self._files = render(self.ir, "cpp")
            except CodegenError as error:
                raise NotCompilable(f"--controller cpp: {error}") from error
        return self._files

    @property
    def sources(self) -> tuple[str, ...]:
        """The translation units of the double build (the float C ABI and the CSV main out)."""
        return tuple(sorted(
            path for path in self.generated_files() if path.endswith(".cpp") and "/" not in path
            and path not in ("main.cpp", f"{self.file_base}_float_c.cpp")))

    def _layout(self) -> tuple[list[tuple[str, int | None]], dict[str, int]]:
        """Where the signals sit in `PREFIX_sil_signals`'s copy: its elements, by key.

        Returns:
            Every element of every signal in plan order (identifier, index or None), and the
            position of every scalar signal's key among them.
        """
        from ib2c.codegen.naming import Namer
        from ib2c.codegen.plan import build_plan

        self.generated_files()  # first: what the generator refuses is refused before planning
        plan = build_plan(self.ir, Namer())
        elements: list[tuple[str, int | None]] = [
            (v.ident, None) if not v.length else (v.ident, k)
            for v in plan.signals for k in range(max(v.length, 1))]
        position = {element: k for k, element in enumerate(elements)}
        signals = {key: position[(read.ident, read.index)]
                   for key, read in plan.by_key.items()
                   if read.place == "signal" and (read.ident, read.index) in position}
        return elements, signals

    def _cached_layout(self) -> tuple[list[tuple[str, int | None]], dict[str, int]] | None:
        """The layout kept beside a built library, or None (not built, or unreadable)."""
        if not self.built():
            return None
        try:
            kept = json.loads((self.folder / LAYOUT).read_text(encoding="utf-8"))
            return [(ident, index) for ident, index in kept["elements"]], kept["signals"]
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def built(self) -> bool:
        """Tell whether the library is in the cache."""
        return self.library.is_file()

    def build(self) -> Path:
        """Compile the library into the cache unless it is there; return its path.

        Raises:
            CompilerMissing: no C++ compiler on PATH.
            NotCompilable: the compiler failed.
        """
        if self.built():
            return self.library
        if self.compiler is None:
            raise CompilerMissing("--controller cpp needs a C++ compiler (g++, c++ or the one "
                                  "CXX names) on PATH, and none was found; use --controller "
                                  "python or interpreter")
        from ib2c.codegen.writer import write

        # Parallel runs may build the same controller: each builds aside, then renames.
        own = self.folder.with_name(f"{self.folder.name}.{os.getpid()}.tmp")
        shutil.rmtree(own, ignore_errors=True)
        files = {**self.generated_files(), SHIM: self._shim()}
        write(files, own)
        (own / LAYOUT).write_text(json.dumps({"elements": self.elements,
                                              "signals": self.signals}), encoding="utf-8")
        units = [*self.sources, SHIM]
        # One compiler per unit, all at once: the units are independent.
        jobs = [subprocess.Popen([self.compiler, *FLAGS, f"-I{own}", f"-I{own / 'include'}",
                                  "-c", unit, "-o", f"{unit}.o"], cwd=own,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                for unit in units]
        failures = [job.communicate()[1].decode(errors="replace") for job in jobs]
        if not any(job.returncode for job in jobs):
            linked = subprocess.run([self.compiler, "-shared", *(f"{u}.o" for u in units), "-o",
                                     LIBRARY], cwd=own, capture_output=True, text=True)
            failures = [linked.stderr] if linked.returncode else []
        else:
            failures = [text for job, text in zip(jobs, failures, strict=True) if job.returncode]
        if failures:
            shutil.rmtree(own, ignore_errors=True)
            raise NotCompilable(f"compiling the C++ controller of `{self.ir.name}` failed:\n"
                                + failures[0][:2000])
        try:
            own.rename(self.folder)
        except OSError:  # another run finished first: its library is the same
            shutil.rmtree(own, ignore_errors=True)
        return self.library

    def _shim(self) -> str:
        copies = "\n".join(
            f"  out[{k}] = s.{ident}{'' if index is None else f'[{index}]'};"
            for k, (ident, index) in enumerate(self.elements))
        return (f'#include <cstddef>\n#include "{self.file_base}.hpp"\n\n'
                f'extern "C" std::size_t {self.prefix}_sil_signals(const void* handle, '
                "double* out) {\n"
                f"  const auto& s = static_cast<const {self.namespace}::Controller<double>*>"
                "(handle)->signals();\n"
                f"{copies}\n  (void)s;\n  (void)out;\n  return {len(self.elements)}u;\n}}\n")


class CompiledController:
    """The compiled C++ controller of `ir`, shaped like the interpreter.

    Args:
        ir: the network.
        build: its build (default: a fresh `ControllerBuild(ir)`), compiled unless cached.

    Raises:
        CompilerMissing: no compiler and no cached library.
        NotCompilable: the network builds maps or plans, has a skill without a C++
            counterpart, or its build failed.
    """

    def __init__(self, ir: NetworkIR, build: ControllerBuild | None = None) -> None:
        mapping = map_skills(ir)
        if mapping:
            raise NotCompilable(f"--controller cpp cannot show the maps and plans of "
                                f"{', '.join(f'`{n}`' for n in mapping)}; use --controller "
                                "python or interpreter")
        build = build or ControllerBuild(ir)
        library = ctypes.CDLL(str(build.build()))
        prefix = build.prefix
        version = library[f"{prefix}_abi_version"]()
        if version != ABI_VERSION:
            raise NotCompilable(f"the compiled controller has runtime ABI {version}, this "
                                f"ib2c expects {ABI_VERSION}; remove {build.folder}")
        self.input_names = tuple(i.name for i in ir.inputs)
        self.input_shapes = tuple(tuple(i.shape) for i in ir.inputs)
        self.output_names = tuple(o.name for o in ir.outputs)
        self.positions = build.signals
        handle = ctypes.c_void_p
        double_p = ctypes.POINTER(ctypes.c_double)
        size = ctypes.c_size_t
        create = library[f"{prefix}_create"]
        create.restype = handle
        self._destroy = library[f"{prefix}_destroy"]
        self._destroy.argtypes = [handle]
        self._reset = library[f"{prefix}_reset"]
        self._reset.argtypes = [handle]
        self._step = library[f"{prefix}_step"]
        self._step.argtypes = [handle, double_p, size, double_p, size]
        self._row = library[f"{prefix}_row"]
        self._row.argtypes = [handle, double_p, size]
        self._signals = library[f"{prefix}_sil_signals"]
        self._signals.argtypes = [handle, double_p]
        self._signals.restype = size
        self._set_param = library[f"{prefix}_set_param"]
        self._set_param.argtypes = [handle, ctypes.c_char_p, ctypes.c_double]
        self._set_param.restype = ctypes.c_int
        counts = [library[f"{prefix}_{what}_count"] for what in ("input", "output", "column")]
        for function in counts:
            function.restype = size
        n_inputs, n_outputs, n_columns = (function() for function in counts)
        self.handle = create()
        if not self.handle:
            raise MemoryError("the compiled controller could not be created")
        self.library = library
        self.input_buffer = (ctypes.c_double * n_inputs)()
        # numpy fills the buffer from a list of floats several times faster than ctypes.
        self.input_array = np.frombuffer(self.input_buffer, dtype=float)
        self.output_buffer = (ctypes.c_double * n_outputs)()
        self.row_buffer = (ctypes.c_double * n_columns)()
        self.signal_buffer = (ctypes.c_double * max(len(build.elements), 1))()
        # The step's arguments, bound once: a cycle only copies values in and out.
        self._step_arguments = (self.handle, self.input_buffer, n_inputs, self.output_buffer,
                                n_outputs)
        # Where each output sits in the flat output array; a vector output is a list.
        self._spans: list[tuple[str, int, int | None]] = []
        first = 0
        for output in ir.outputs:
            length = output.ref.shape[0] if output.ref.shape else None
            self._spans.append((output.name, first, length))
            first += length or 1
        self.cycle = 0
        self.signal_cycle = -1

    def reset(self) -> None:
        """Back to the state before the first cycle."""
        self._reset(self.handle)
        self.cycle = 0
        self.signal_cycle = -1

    def set_param(self, key: str, value: float) -> None:
        """Change a param between cycles (`reset` keeps it); KeyError if there is none."""
        if self._set_param(self.handle, key.encode(), float(value)):
            raise KeyError(key)

    def step_values(self, inputs: list[float]) -> None:
        """Run one cycle with inputs in input-column order (vectors element by element)."""
        self.input_array[:] = inputs
        if self._step(*self._step_arguments):
            raise ValueError("the compiled controller refused the input count")
        self.cycle += 1

    @property
    def outputs(self) -> dict:
        """The network outputs of the last cycle."""
        flat = self.output_buffer[:]
        return {name: flat[first] if length is None else flat[first:first + length]
                for name, first, length in self._spans}

    def row(self) -> list[float]:
        """The last cycle's trace row without the cycle column."""
        self._row(self.handle, self.row_buffer, len(self.row_buffer))
        return self.row_buffer[:]

    def signal(self, key: str) -> float:
        """Any scalar signal of the last cycle by key, e.g. `pose.x`."""
        if self.signal_cycle != self.cycle:
            # One copy of every signal per cycle, however many are read.
            self._signals(self.handle, self.signal_buffer)
            self.signal_cycle = self.cycle
        return self.signal_buffer[self.positions[key]]

    def __del__(self) -> None:
        handle = getattr(self, "handle", None)
        if handle:
            self._destroy(handle)
            self.handle = None
