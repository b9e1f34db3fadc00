"""Time marks shared by a run's plots, so a moment on the path can be found among the signals.

`trajectory.png` colours the path by time and puts a labelled dot every `step` seconds on it;
`behaviours.png` draws a line at the same seconds in every panel over a strip in the same
colour map. A step from a short list of round numbers keeps at most `MOST` marks per run.

>>> step(83.5), marks(83.5).tolist()
(10.0, [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0])
>>> step(15.0), step(0.0)
(2.0, 1.0)
"""

from __future__ import annotations

import numpy as np

COLOURS = "viridis"
MOST = 9
_STEPS = (0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0, 1800.0)


def step(duration: float) -> float:
    """The seconds between marks for a run of `duration` [s]."""
    return next((s for s in _STEPS if duration / s <= MOST), _STEPS[-1]) if duration > 0 else 1.0


def marks(duration: float) -> np.ndarray:
    """The marked times [s] of a run of `duration` [s]: every step after the start."""
    every = step(duration)
    return np.arange(every, duration + 1e-9, every)
