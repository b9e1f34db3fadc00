"""Reproducer files: one YAML file per failing input, and replaying them.

`out/fuzz/crash-KIND-HASH.yaml` holds the failure's kind and class, the command line, the
last lines of output and every file of the input (as text when it is printable UTF-8, as
base64 otherwise). `python -m tests.fuzz --replay FILE` runs it again in a fresh workspace.
"""

from __future__ import annotations

import base64
import hashlib
import io
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.scalarstring import LiteralScalarString

from tests.fuzz.case import Case, failure_class
from tests.fuzz.runner import Failure
from tests.fuzz.targets import TARGETS

HEADER = "# ib2c fuzz reproducer; run it again with: python -m tests.fuzz --replay THIS_FILE\n"


def _printable(text: str) -> bool:
    return all(c.isprintable() or c in "\n\t" for c in text)


def _block(text: str) -> Any:
    """Text as a literal block when YAML can carry it that way, else as a quoted string."""
    if _printable(text) and not any(line != line.rstrip() for line in text.splitlines()):
        return LiteralScalarString(text)
    return text


def _file_entry(content: bytes) -> dict[str, Any]:
    try:
        text = content.decode("utf-8")
    except UnicodeDecodeError:
        text = None
    if text is not None and _printable(text) and len(text) < 20_000 and "\r" not in text:
        return {"text": _block(text)}
    return {"base64": base64.b64encode(content).decode("ascii")}


def describe(failure: Failure, seed: int | None) -> dict[str, Any]:
    """The reproducer document of a failure."""
    case, outcome = failure.case, failure.outcome
    return {
        "kind": outcome.kind, "class": failure_class(case, outcome), "detail": outcome.detail,
        "alone": outcome.alone, "exit_code": outcome.code, "target": case.target,
        "generator": case.generator, "seed": seed, "index": failure.index,
        "argv": ["ib2c", *TARGETS[case.target].argv(case.flags)],
        "flags": list(case.flags),
        "output": _block(outcome.output),
        "files": {name: _file_entry(content) for name, content in case.files.items()},
    }


class ReproducerWriter:
    """Writes reproducers as failures arrive, at most `per_class` for each failure class."""

    def __init__(self, directory: Path, seed: int | None, per_class: int = 3) -> None:
        self.directory = directory
        self.seed = seed
        self.per_class = per_class
        self.counts: dict[str, int] = {}
        self.written: list[Path] = []
        self.yaml = YAML()
        self.yaml.width = 100

    def add(self, failure: Failure) -> Path | None:
        """Write the reproducer of a failure unless its class has enough; return its path."""
        document = describe(failure, self.seed)
        signature = document["class"]
        self.counts[signature] = self.counts.get(signature, 0) + 1
        if self.counts[signature] > self.per_class:
            return None
        digest = hashlib.sha1(repr((signature, sorted(failure.case.files.items())))
                              .encode()).hexdigest()[:10]
        self.directory.mkdir(parents=True, exist_ok=True)
        path = self.directory / f"crash-{failure.outcome.kind}-{digest}.yaml"
        stream = io.StringIO()
        self.yaml.dump(document, stream)
        path.write_text(HEADER + stream.getvalue(), encoding="utf-8")
        self.written.append(path)
        return path


def write_reproducers(failures: list[Failure], directory: Path, seed: int | None,
                      per_class: int = 3) -> list[Path]:
    """Write up to `per_class` reproducers of each failure class; return their paths."""
    writer = ReproducerWriter(directory, seed, per_class)
    for failure in failures:
        writer.add(failure)
    return writer.written


def read_reproducer(path: Path) -> Case:
    """The input a reproducer file describes."""
    document = YAML(typ="safe").load(path.read_text(encoding="utf-8"))
    files = {name: (entry["text"].encode("utf-8") if "text" in entry
                    else base64.b64decode(entry["base64"]))
             for name, entry in document["files"].items()}
    return Case(document["target"], document["generator"], files,
                tuple(document.get("flags", ())))
