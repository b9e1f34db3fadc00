"""The closed-form 2-D alignment of ICP's pairs on lists, summed as the C++ `planar_alignment`.

θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ')), T = m̄ − R(θ) d̄ (`icp.planar_alignment`, book
§6.2.2), the centred sums expanded as Σ x x' − n x̄ x̄'. The eight sums run left to right over
the paired points in index order, as the C++ loop adds them (numpy's pairwise sums and dot
products may differ from them in the last bits), and nothing is allocated.

>>> paired_alignment([1.0, 0.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], [0, 1], [True, True], 2)
(1.5707963267948966, 1.0, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def paired_alignment(model_x: Sequence[float], model_y: Sequence[float],
                     data_x: Sequence[float], data_y: Sequence[float], nearest: Sequence[int],
                     paired: Sequence[bool], count: int) -> tuple[float, float, float]:
    """The motion m ≈ R(θ) d + T of the paired data points onto their model points.

    Args:
        model_x: x′ of the model points [m].
        model_y: y′ of the model points [m].
        data_x: x of the data points [m].
        data_y: y of the data points [m].
        nearest: the model point of each data point.
        paired: whether each data point is paired.
        count: data points to read; at least one is paired.

    Returns:
        (θ [rad], Tx [m], Ty [m]).
    """
    n = 0
    smx = smy = sdx = sdy = 0.0
    sxx = syy = sxy = syx = 0.0
    for i in range(count):
        if not paired[i]:
            continue
        k = nearest[i]
        mx, my, dx, dy = model_x[k], model_y[k], data_x[i], data_y[i]
        smx += mx
        smy += my
        sdx += dx
        sdy += dy
        sxx += dx * mx
        syy += dy * my
        sxy += dx * my
        syx += dy * mx
        n += 1
    size = float(n)
    mx, my, dx, dy = smx / size, smy / size, sdx / size, sdy / size
    theta = math.atan2((sxy - size * dx * my) - (syx - size * dy * mx),
                       (sxx - size * dx * mx) + (syy - size * dy * my))
    c, s = math.cos(theta), math.sin(theta)
    return theta, mx - (c * dx - s * dy), my - (s * dx + c * dy)
