"""Whether this process may fork a child that runs Python.

`os.fork` copies only the calling thread: a lock another thread held at the fork (the
import lock, a logging handler's, an allocator's) stays locked in the child forever, and the
child can hang on it. The children of ib2c (the check's samples, `ib2c.designer.sample_process`,
and the flow rule's second part, `ib2c.designer.checks.activity_flow`, through `ForkedCall`;
`ib2c sim`'s writer and plots, `ib2c.runtime.child_report`) are therefore forked only where
`os.fork` exists and no other thread runs; elsewhere their work runs in the process itself.

>>> fork_allowed() == (hasattr(os, "fork") and threading.active_count() == 1)
True
"""

from __future__ import annotations

import contextlib
import gc
import os
import pickle
import signal
import threading
from collections.abc import Callable


def fork_allowed() -> bool:
    """Whether `os.fork` exists and the calling thread is the process's only one."""
    return hasattr(os, "fork") and threading.active_count() == 1


class ForkedCall:
    """`work()` run in a forked child; its answer comes back pickled through a pipe.

    A child that fails, is killed or answers something unreadable gives no answer (None), and
    the caller does the work itself. The child leaves by `os._exit`: it runs none of the
    parent's exit handlers and flushes none of its buffers. Use `start`, which returns None
    where no child may be forked (`fork_allowed`) or none could be.
    """

    def __init__(self, pid: int, read: int) -> None:
        self._child: tuple[int, int] | None = (pid, read)

    @classmethod
    def start(cls, work: Callable[[], object]) -> ForkedCall | None:
        """Fork a child that runs `work` (None: not forked)."""
        if not fork_allowed():
            return None
        try:
            read, write = os.pipe()
        except OSError:  # no descriptors left
            return None
        try:
            pid = os.fork()
        except OSError:
            os.close(read)
            os.close(write)
            return None
        if pid:
            os.close(write)
            return cls(pid, read)
        code = 1
        try:  # the child: whatever happens, it leaves through os._exit
            os.close(read)
            # The inherited heap stays out of the collections, which would otherwise write
            # the header of every object in it and so copy every page.
            gc.freeze()
            data = pickle.dumps(work(), protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(write, "wb") as stream:
                stream.write(data)
            code = 0
        except BaseException:  # noqa: BLE001, S110 - the parent does the work again
            pass
        finally:
            os._exit(code)

    def answer(self) -> object | None:
        """The child's answer, once it has given it (None: it gave none whole)."""
        if self._child is None:
            return None
        pid, read = self._child
        self._child = None
        chunks = []
        with contextlib.suppress(OSError), os.fdopen(read, "rb") as stream:
            chunks.append(stream.read())
        try:
            _, status = os.waitpid(pid, 0)
        except ChildProcessError:
            return None
        if not os.WIFEXITED(status) or os.WEXITSTATUS(status) != 0:
            return None
        try:
            return pickle.loads(b"".join(chunks))  # noqa: S301 - this process's own child
        except Exception:  # noqa: BLE001 - a truncated or garbled answer is no answer
            return None

    def close(self) -> None:
        """End a child whose answer was not asked for (an error in the caller), and reap it."""
        if self._child is None:
            return
        pid, read = self._child
        self._child = None
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(OSError):
            os.close(read)
        with contextlib.suppress(ChildProcessError):
            os.waitpid(pid, 0)
