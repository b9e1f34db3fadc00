"""What every description model shares: the identifier pattern and the strict base model.

Kept apart from the network language (`ib2c.designer.language`), so that the robot, world and
sweep models load without it.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, StringConstraints

IDENTIFIER = r"^[A-Za-z_][A-Za-z0-9_]*$"

Identifier = Annotated[str, StringConstraints(pattern=IDENTIFIER, max_length=128)]


class Strict(BaseModel):
    """Base: unknown keys are errors, values are not coerced between kinds."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, frozen=True)
