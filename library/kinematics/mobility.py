"""Degree of mobility, steerability and maneuverability of a wheel layout (book §2.4).

Following Siegwart & Nourbakhsh: the no-sliding rows of all fixed and steerable standard
wheels form C₁; δ_m = 3 − rank C₁, δ_s = rank of the steerable wheels' rows, δ_M = δ_m + δ_s.
Evaluated at the given steering angles, which must share an instantaneous centre of rotation
for the layout to be able to move at all.

>>> from ib2c.library.kinematics.wheel_constraints import Wheel
>>> differential = [Wheel.at(0.0, 0.25, 0.0, 0.1), Wheel.at(0.0, -0.25, 0.0, 0.1)]
>>> mobility(differential)
Mobility(mobility=2, steerability=0, maneuverability=2)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ib2c.library.kinematics.wheel_constraints import Wheel, WheelType

_RANK_TOLERANCE = 1e-9


class Mobility(NamedTuple):
    """The three §2.4 measures of a wheel layout.

    Attributes:
        mobility: δ_m, independent motions the wheel speeds can produce.
        steerability: δ_s, independently controllable steering freedoms.
        maneuverability: δ_M = δ_m + δ_s.
    """

    mobility: int
    steerability: int
    maneuverability: int


def _rank(rows: list[np.ndarray]) -> int:
    if not rows:
        return 0
    return int(np.linalg.matrix_rank(np.array(rows), tol=_RANK_TOLERANCE))


def mobility(wheels: Sequence[Wheel]) -> Mobility:
    """Compute δ_m, δ_s and δ_M of a wheel layout.

    Args:
        wheels: the layout; castor and Swedish wheels add no sliding constraint.

    Returns:
        The three measures.

    >>> from ib2c.library.kinematics.wheel_constraints import Wheel, WheelType
    >>> import math
    >>> mecanum = [Wheel.at(x, y, 0.0, 0.05, WheelType.SWEDISH, math.pi / 4)
    ...            for x, y in ((0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2))]
    >>> mobility(mecanum).maneuverability
    3
    """
    constrained = [wheel.sliding_row() for wheel in wheels if wheel.constrains_sliding()]
    steerable = [wheel.sliding_row() for wheel in wheels if wheel.type is WheelType.STEERABLE]
    degree = 3 - _rank(constrained)
    steering = min(_rank(steerable), 2)
    return Mobility(degree, steering, degree + steering)
