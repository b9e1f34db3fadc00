r"""A command module's docstring as the description its `--help` prints.

The docstring is written for both readers of the source and users: it may name the modules
that implement a part (`(see `ib2c.runtime.binding`)`) and repeat the synopsis, which argparse
prints as the usage line already. The help keeps the user's part: paragraphs re-wrapped to the
terminal, without the synopsis and the references into the source.

>>> print(description('''Run it.
...
... `ib2c x FILE [-o DIR]`
...
... Reads FILE (see `ib2c.runtime.reader`) and writes DIR (`ib2c.runtime.out`, `docs/x.md`).
... How it chooses: `ib2c.runtime.choice`. Exit codes: 0 done.
...
... `ib2c x FILE` then prints its name.
... ''', width=60))
Run it.
<BLANKLINE>
Reads FILE and writes DIR (`docs/x.md`). Exit codes: 0 done.
<BLANKLINE>
Then prints its name.
"""

from __future__ import annotations

import re
import shutil
import textwrap

_SYNOPSIS = re.compile(r"`ib2c \w[^`]*`\s*", re.S)
_MODULE = r"`ib2c\.[\w.]+`"
# "(see `ib2c.a` and `ib2c.b`)", "(`ib2c.a`)"; in a list with other things, only the module.
_ASIDE = re.compile(rf"\s*\((?:see )?{_MODULE}(?:(?:,| and) {_MODULE})*\)")
_IN_LIST = re.compile(rf"{_MODULE}, ")
# A sentence that only points into the source: "How the default is chosen: `ib2c.a`."
_POINTER = re.compile(rf"(?:(?<=\. )|^)[^.]*?: {_MODULE}\.\s*", re.M)


def description(doc: str | None, width: int | None = None) -> str | None:
    """The `--help` description of a command whose module docstring is `doc`."""
    if not doc:
        return doc
    width = width or min(shutil.get_terminal_size((80, 24)).columns - 2, 98)
    paragraphs = []
    for paragraph in re.split(r"\n\s*\n", doc.strip()):
        text = " ".join(paragraph.split())
        synopsis = _SYNOPSIS.match(text)
        if synopsis:  # alone, or leading a sentence: "`ib2c x FILE` compiles …"
            text = text[synopsis.end():]
            text = text[:1].upper() + text[1:]
        text = _POINTER.sub("", _IN_LIST.sub("", _ASIDE.sub("", text))).strip()
        if text:
            paragraphs.append(textwrap.fill(text, width))
    return "\n\n".join(paragraphs)
