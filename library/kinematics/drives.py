"""The drive catalogue: build any supported drive's kinematics by name.

`make_drive(kind, **params)` constructs the drive; `DRIVE_KINDS` lists the names in a fixed
order. Every drive implements `DriveKinematics` (body velocity ↔ actuator commands).

>>> drive = make_drive("differential", track_width=0.5, wheel_radius=0.1)
>>> [port.name for port in drive.commands], drive.forward(drive.inverse(0.5, 0.0, 2.0))
(['left', 'right'], (0.5, 0.0, 2.0))
"""

from __future__ import annotations

import inspect
import math

from ib2c.library.kinematics.car_drives import AckermannDrive, DoubleAckermannDrive, TricycleDrive
from ib2c.library.kinematics.differential import DifferentialDrive
from ib2c.library.kinematics.drive_base import DriveKinematics
from ib2c.library.kinematics.mecanum import MecanumDrive
from ib2c.library.kinematics.steered_drives import (
    OmniSteeredDrive,
    OmniTwoSteeredDrive,
    SynchroDrive,
)

__all__ = ["DRIVE_KINDS", "DriveKinematics", "drive_class", "make_drive"]

_DRIVES: dict[str, type[DriveKinematics]] = {
    cls.kind: cls
    for cls in (
        DifferentialDrive,
        TricycleDrive,
        AckermannDrive,
        DoubleAckermannDrive,
        SynchroDrive,
        OmniSteeredDrive,
        MecanumDrive,
        OmniTwoSteeredDrive,
    )
}

DRIVE_KINDS: tuple[str, ...] = tuple(_DRIVES)


def drive_class(kind: str) -> type[DriveKinematics]:
    """The class implementing drive `kind`.

    Raises:
        ValueError: if `kind` is not one of `DRIVE_KINDS`.

    >>> drive_class("differential").__name__
    'DifferentialDrive'
    """
    try:
        return _DRIVES[kind]
    except KeyError:
        raise ValueError(f"unknown drive kind {kind!r}; known: {', '.join(DRIVE_KINDS)}") from None


def make_drive(kind: str, **params: float) -> DriveKinematics:
    """Construct the kinematics of drive `kind` from its geometric parameters.

    Args:
        kind: one of `DRIVE_KINDS`.
        **params: the drive's constructor parameters, SI units [m, rad].

    Raises:
        ValueError: on an unknown kind, an unknown or missing parameter, or a non-finite
            or non-positive dimension.

    >>> make_drive("differential", track_width=0.5, wheel_radius=0.1).kind
    'differential'
    >>> DRIVE_KINDS[-1]
    'omni_two_steered'
    >>> make_drive("differential", track=0.5, wheel_radius=0.1)
    Traceback (most recent call last):
    ...
    ValueError: differential: unknown parameter(s) track; expected track_width, wheel_radius
    """
    cls = drive_class(kind)
    accepted = [name for name in inspect.signature(cls.__init__).parameters if name != "self"]
    unknown = sorted(set(params) - set(accepted))
    if unknown:
        raise ValueError(f"{kind}: unknown parameter(s) {', '.join(unknown)}; "
                         f"expected {', '.join(accepted)}")
    try:
        values = {name: float(value) for name, value in params.items()}
        bound = inspect.signature(cls.__init__).bind(None, **values)
    except TypeError as error:
        raise ValueError(f"{kind}: {error}; expected {', '.join(accepted)}") from None
    if any(not math.isfinite(value) for value in values.values()):
        raise ValueError(f"{kind}: parameters must be finite, got {values}")
    return cls(**{name: value for name, value in bound.arguments.items() if name != "self"})
