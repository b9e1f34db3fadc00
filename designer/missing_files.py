"""What to say of a file that another names but that does not exist: the name it likely means.

>>> import tempfile
>>> folder = Path(tempfile.mkdtemp())
>>> _ = (folder / "network.yaml").write_text("ib2c: 1")
>>> missing_file_hint(folder / "netwrok.yaml", "netwrok.yaml", "the sweep file")
'did you mean `network.yaml`?'
>>> missing_file_hint(folder / "other.yaml", "other.yaml", "the sweep file")
"the path is relative to the sweep file's folder"
"""

from __future__ import annotations

import difflib
import os
from pathlib import Path


def missing_file_hint(path: Path, written: str, owner: str) -> str:
    """`did you mean` a YAML file beside `path`, as `written` would name it, else the base.

    Args:
        path: the file looked for.
        written: how the file that names it wrote it.
        owner: that file, in words (`the network file`), whose folder paths start from.
    """
    try:
        near = sorted(p.name for p in path.parent.glob("*.yaml"))
    except OSError:
        near = []
    close = difflib.get_close_matches(path.name, near, n=1, cutoff=0.8)
    if close:
        return f"did you mean `{os.path.join(os.path.dirname(written), close[0])}`?"
    return f"the path is relative to {owner}'s folder"
