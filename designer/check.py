"""The whole design-time pipeline: load, resolve, run the checks.

>>> result = check_network("tests/fixtures/stimulation_bad_rating.yaml")
>>> [(d.code, d.line) for d in result.errors]
[('P501', 19)]
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ib2c.designer.check_cache import CheckCache, code_fingerprint
from ib2c.designer.checks import CheckContext, run_checks
from ib2c.designer.collection import fewer_collections
from ib2c.designer.diagnostics import Diagnostic

if TYPE_CHECKING:
    from ib2c.designer.ir import NetworkIR
    from ib2c.designer.yaml_source import YamlDocument


@dataclass
class CheckResult:
    """The IR (when it could be built), every diagnostic, and the documents read."""

    ir: NetworkIR | None
    diagnostics: list[Diagnostic]
    documents: dict[str, YamlDocument]

    @property
    def errors(self) -> list[Diagnostic]:
        """The diagnostics of severity error."""
        return [d for d in self.diagnostics if d.is_error]

    @property
    def sources(self) -> dict[str, list[str]]:
        """Source lines by file, for printing (also of files that did not parse)."""
        lines = {name: doc.lines() for name, doc in self.documents.items()}
        for d in self.diagnostics:
            if d.file not in lines and d.code not in ("E100", "E303"):
                try:
                    lines[d.file] = Path(d.file).read_text(encoding="utf-8").splitlines()
                except (OSError, UnicodeDecodeError):
                    lines[d.file] = []
        return lines


def check_network(path: Path | str, shown: str | None = None,
                  robot: Path | str | None = None, allow_outside: bool = False,
                  cache: CheckCache | None = None, **options) -> CheckResult:
    """Build the network at `path` and, when it resolves, run every design rule on it.

    `robot` names the robot file whose values `robot.PATH` reads, instead of the network's;
    `allow_outside` lets group files lie outside the network's folder. With a `cache`, a
    network it holds as proved skips the rules (its result has the build's diagnostics only,
    none of the rules' warnings; `ib2c.designer.check_cache`), and one the rules find free of
    errors is kept there; so is its build, and a network whose files are unchanged since is
    not built again either (its result holds no documents: it has no error to show).
    """
    # The code's fingerprint (a stat of every designer and library source) taken once.
    fingerprint = code_fingerprint() if cache else ""
    build_key = cache.build_key(path, shown, robot, allow_outside, options, fingerprint) \
        if cache else ""
    kept = cache.built(build_key) if cache else None
    if kept is not None:
        ir, diagnostics = kept
        return CheckResult(ir, sorted(diagnostics, key=Diagnostic.sort_key), {})
    from ib2c.designer.resolve import build  # the language and the resolver, when needed

    with fewer_collections():
        built = build(path, shown, robot, allow_outside)
        diagnostics = list(built.diagnostics)
        if built.ir is not None and cache:
            key = cache.key(built.ir, {name: document.sha256 for name, document
                                       in built.documents.items()}, robot, options, fingerprint)
            # Taken before the rules run: they keep what they derive on the IR's objects.
            kept_build = cache.pack_build(build_key, built, key)
            proved = cache.proved(key)
            if not proved:
                found = run_checks(CheckContext(built.ir, options))
                diagnostics += found
                proved = not any(d.is_error for d in found)
                if proved:
                    cache.remember(key)
            if proved and kept_build is not None:
                cache.keep_build(build_key, kept_build)
        elif built.ir is not None:
            diagnostics += run_checks(CheckContext(built.ir, options))
    diagnostics.sort(key=Diagnostic.sort_key)
    return CheckResult(built.ir, diagnostics, built.documents)
