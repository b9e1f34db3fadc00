"""The sensor models a simulator drives: geometric truth in, a realistic reading out.

Every model is constructed from its parameters (SI units) and offers
`measure(truth, rng, ...)` with a `numpy.random.Generator`; stateful ones (drifting bias,
bumper hold, lost ticks) have `reset()`.

- `EncoderModel(ticks_per_revolution).measure(wheel_angle) -> int`
- `BumperModel().measure(contact) -> float`, `SwitchModel`, `ForceSensorModel`
- `CompassModel(...).measure(true_heading, rng, disturbance=(0, 0)) -> float`
- `InclinometerModel(...).measure(true_roll, true_pitch, rng) -> (roll, pitch)`
- `GyroModel(bias, bias_drift, noise, ...).measure(true_rate, dt, rng)`
- `AccelerometerModel(bias, bias_drift, noise, ...).measure(true_specific_force, dt, rng)`
- `InfraredModel(...).measure(true_range, rng) -> float`
- `SonarModel(...).measure(true_range, incidence_angle, rng) -> float`
- `LaserScannerModel(...).measure(true_ranges, rng) -> numpy.ndarray`

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> LaserScannerModel(sigma=0.0).measure(np.array([1.0, np.inf]), rng).tolist()
[1.0, 8.0]
"""

from ib2c.library.sensing.compass import CompassModel
from ib2c.library.sensing.encoder import EncoderModel
from ib2c.library.sensing.inclinometer import InclinometerModel
from ib2c.library.sensing.inertial import AccelerometerModel, GyroModel
from ib2c.library.sensing.infrared import InfraredModel
from ib2c.library.sensing.laser import LaserScannerModel
from ib2c.library.sensing.tactile import BumperModel, ForceSensorModel, SwitchModel
from ib2c.library.sensing.ultrasonic import SonarModel

__all__ = [
    "AccelerometerModel",
    "BumperModel",
    "CompassModel",
    "EncoderModel",
    "ForceSensorModel",
    "GyroModel",
    "InclinometerModel",
    "InfraredModel",
    "LaserScannerModel",
    "SonarModel",
    "SwitchModel",
]
