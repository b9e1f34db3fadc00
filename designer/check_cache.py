"""Networks proved before: a check that found no error, remembered by what it read.

`ib2c sim` proves its network before the first cycle; run after run of an unchanged network the
proofs (z3 and the interval arithmetic) say the same and take a third of its start-up.
`CheckCache` remembers that the checks found no error, keyed by a sha256 over

- the content of every file the build read (the network and every group it includes),
- the robot file whose values `robot.PATH` read, when there is one,
- the check's options,
- ib2c's version and the size and modification time of every source file of the designer
  and the skill library (whose rules and declarations the checks run), so an edited checkout
  proves again.

Each proved key is one file `checks/DIGEST` under the user's cache folder (`cache_folder()`)
holding the key itself: a file cut short or overwritten with anything else fails the
comparison and the network is proved again. A writer writes a temporary file beside it and
renames it over the name, which is atomic, so concurrent runs never read half a file. A cache
that cannot be written (read-only, full) is no error: the network is proved every run. Only
a result without errors is kept, and keeping it drops the checks' warnings, so only callers
that show errors alone (`ib2c sim`) read the cache; `ib2c check` always proves.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

from ib2c.designer.ir import NetworkIR
from ib2c.designer.yaml_source import YamlDocument


def cache_folder() -> Path:
    """The user's ib2c cache: `IB2C_CACHE`, else `XDG_CACHE_HOME/ib2c`, else `~/.cache/ib2c`."""
    root = os.environ.get("IB2C_CACHE")
    if root:
        return Path(root)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "ib2c"


def code_fingerprint() -> str:
    """ib2c's version, the size and modification time of every designer and library source."""
    import ib2c
    import ib2c.designer
    import ib2c.library

    parts = [ib2c.__version__]
    for package in (ib2c.designer, ib2c.library):
        root = Path(package.__file__).parent
        for path in sorted(root.rglob("*.py")):
            status = path.stat()
            parts.append(f"{package.__name__}/{path.relative_to(root)}:{status.st_size}:"
                         f"{status.st_mtime_ns}")
    return "\n".join(parts)


class CheckCache:
    """Which networks the checks found free of errors before.

    Args:
        folder: where the keys live (default `cache_folder() / "checks"`).
    """

    def __init__(self, folder: Path | None = None) -> None:
        self.folder = folder if folder is not None else cache_folder() / "checks"

    @staticmethod
    def key(ir: NetworkIR, documents: dict[str, YamlDocument], robot: Path | str | None,
            options: dict) -> str:
        """What the checks of `ir` depend on, as text (see the module docstring).

        Args:
            ir: the network built from `documents`.
            documents: every file the build read, by name.
            robot: the robot file `robot.PATH` values were read from (the network's `robot:`
                when None).
            options: the options the checks run with.
        """
        robot_path = robot if robot is not None else ir.robot
        try:
            robot_sha = (hashlib.sha256(Path(robot_path).read_bytes()).hexdigest()
                         if robot_path is not None else "none")
        except OSError:
            robot_sha = "unreadable"
        files = "\n".join(f"{name}:{document.sha256}" for name, document in
                          sorted(documents.items()))
        return (f"{files}\nrobot:{robot_sha}\noptions:{sorted(options.items())!r}\n"
                f"{code_fingerprint()}\n")

    def _path(self, key: str) -> Path:
        return self.folder / hashlib.sha256(key.encode()).hexdigest()

    def proved(self, key: str) -> bool:
        """Tell whether the checks found no error for `key` before."""
        try:
            return self._path(key).read_text(encoding="utf-8") == key
        except (OSError, UnicodeDecodeError):
            return False

    def remember(self, key: str) -> None:
        """Keep that the checks found no error for `key` (quietly nothing when it cannot)."""
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(dir=self.folder, prefix=".proving-")
            try:
                with os.fdopen(handle, "w", encoding="utf-8") as stream:
                    stream.write(key)
                os.replace(temporary, self._path(key))
            except BaseException:
                os.unlink(temporary)
                raise
        except OSError:
            pass
