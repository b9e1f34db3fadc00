"""Whether this process may fork a child that runs Python.

`os.fork` copies only the calling thread: a lock another thread held at the fork (the
import lock, a logging handler's, an allocator's) stays locked in the child forever, and the
child can hang on it. The children of ib2c (the check's samples, `ib2c.designer.sample_process`;
`ib2c sim`'s writer and plots, `ib2c.runtime.child_report`) are therefore forked only where
`os.fork` exists and no other thread runs; elsewhere their work runs in the process itself.

>>> fork_allowed() == (hasattr(os, "fork") and threading.active_count() == 1)
True
"""

from __future__ import annotations

import os
import threading


def fork_allowed() -> bool:
    """Whether `os.fork` exists and the calling thread is the process's only one."""
    return hasattr(os, "fork") and threading.active_count() == 1
