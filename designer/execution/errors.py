"""The error of a cycle that failed, apart from the interpreter that raises it.

Callers that catch it (`ib2c sim`, sweeps) import it from here without importing the
interpreter, which a compiled controller never needs.
"""

from __future__ import annotations


class CycleError(RuntimeError):
    """A node failed while running a cycle (a library skill raised, say)."""

    def __init__(self, cycle: int, node: str, cause: BaseException) -> None:
        super().__init__(f"cycle {cycle}: node `{node}` failed: {type(cause).__name__}: {cause}")
        self.cycle = cycle
        self.node = node
