"""JSON for vector files: NaN as null, infinities as "inf" / "-inf", numpy values as numbers.

Plain Python and numpy only, like the generators that use it, which never import the product.

>>> plain({"a": [float("nan"), float("inf"), 2]})
{'a': [None, 'inf', 2]}
"""

from __future__ import annotations

import math

import numpy as np


def plain(value):
    """NaN → null, numpy numbers → floats, recursively."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, bool | str) or value is None:
        return value
    if isinstance(value, int | np.integer):
        return int(value)
    value = float(value)
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value
