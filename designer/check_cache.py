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

Beside each proved network the cache keeps its build (`keep_build`, in `FOLDER.builds`): the
IR as the build made it (before the rules derive anything on it) and the build's diagnostics
pickled with the sha256 of every network and group file the
build read and of the robot file, keyed by the build's arguments, the working folder and the
code's fingerprint. `built` hands it back while every one of those files holds the same
bytes and the network is still proved, so a run of an unchanged network neither parses its
YAML nor imports the language's models and the resolver (a fifth of `ib2c sim`'s start-up).
An entry that does not unpickle or does not match is a miss. The cache is the user's own
folder, trusted as the compiled controllers kept there are.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ib2c.designer.diagnostics import Diagnostic
    from ib2c.designer.ir import NetworkIR
    from ib2c.designer.resolve import BuildResult


MOST_BUILDS = 200
"""How many kept builds the cache holds at the most (the oldest go first)."""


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
        self.builds = self.folder.with_name(f"{self.folder.name}.builds")

    def key(self, ir: NetworkIR, digests: Mapping[str, str], robot: Path | str | None,
            options: dict, fingerprint: str | None = None) -> str:
        """What the checks of `ir` depend on, as text (see the module docstring).

        Args:
            ir: the network built from the files `digests` names.
            digests: the sha256 of every file the build read, by name.
            robot: the robot file `robot.PATH` values were read from (the network's `robot:`
                when None).
            options: the options the checks run with.
            fingerprint: `code_fingerprint()`, if the caller took it already.
        """
        robot_path = robot if robot is not None else ir.robot
        robot_sha = _digest(str(robot_path)) if robot_path is not None else "none"
        files = "\n".join(f"{name}:{digest}" for name, digest in sorted(digests.items()))
        return (f"{files}\nrobot:{robot_sha}\noptions:{sorted(options.items())!r}\n"
                f"{fingerprint or code_fingerprint()}\n")

    def build_key(self, path: Path | str, shown: str | None, robot: Path | str | None,
                  allow_outside: bool, options: dict, fingerprint: str | None = None) -> str:
        """What a build with these arguments depends on besides the files it reads, as text.

        `fingerprint`: `code_fingerprint()`, if the caller took it already.
        """
        return (f"build\nnetwork:{path}\nshown:{shown}\nfolder:{os.getcwd()}\nrobot:{robot}\n"
                f"outside:{allow_outside}\noptions:{sorted(options.items())!r}\n"
                f"{fingerprint or code_fingerprint()}\n")

    def built(self, key: str) -> tuple[NetworkIR, list[Diagnostic]] | None:
        """The IR and diagnostics kept for the build `key`, while nothing it read changed."""
        try:
            with open(self._path(key, self.builds), "rb") as stream:
                entry: Any = pickle.load(stream)
            if entry["key"] != key or any(_digest(file) != digest
                                          for file, digest in entry["read"].items()):
                return None
            if not self.proved(entry["check"]):
                return None
            return entry["ir"], entry["diagnostics"]
        except Exception:  # noqa: BLE001 - missing, damaged, of other code: built again
            return None

    @staticmethod
    def pack_build(key: str, built: BuildResult, check: str) -> bytes | None:
        """The entry of the build `key` of a network whose check key is `check`, pickled.

        None when the build does not pickle (it is not kept).
        """
        read = dict(built.read)
        if built.robot_file is not None:
            read[str(built.robot_file)] = _digest(str(built.robot_file))
        entry = {"key": key, "read": read, "check": check, "ir": built.ir,
                 "diagnostics": built.diagnostics}
        try:
            return pickle.dumps(entry, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception:  # noqa: BLE001 - an IR that does not pickle is not kept
            return None

    def keep_build(self, key: str, entry: bytes) -> None:
        """Keep the build `key` (`pack_build`) of a network proved (quietly).

        The folder keeps the `MOST_BUILDS` builds written last: every edit of the code or of
        a network makes a new key, and an entry holds a whole IR.
        """
        self._write(self._path(key, self.builds), entry)
        try:
            kept = sorted(self.builds.iterdir(), key=lambda path: path.stat().st_mtime_ns)
            for stale in kept[:-MOST_BUILDS]:
                stale.unlink(missing_ok=True)
        except OSError:  # another run removed one meanwhile, or the folder cannot be read
            pass

    def _path(self, key: str, folder: Path | None = None) -> Path:
        return (folder or self.folder) / hashlib.sha256(key.encode()).hexdigest()

    def proved(self, key: str) -> bool:
        """Tell whether the checks found no error for `key` before."""
        try:
            return self._path(key).read_text(encoding="utf-8") == key
        except (OSError, UnicodeDecodeError):
            return False

    def remember(self, key: str) -> None:
        """Keep that the checks found no error for `key` (quietly nothing when it cannot)."""
        self._write(self._path(key), key.encode())

    @staticmethod
    def _write(path: Path, data: bytes) -> None:
        """`data` into `path`, written aside and renamed (quietly nothing when it cannot)."""
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=".proving-")
            try:
                with os.fdopen(handle, "wb") as stream:
                    stream.write(data)
                os.replace(temporary, path)
            except BaseException:
                os.unlink(temporary)
                raise
        except OSError:
            pass


def _digest(path: str) -> str:
    """The sha256 of the file at `path`, or `missing` when it cannot be read."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return "missing"
