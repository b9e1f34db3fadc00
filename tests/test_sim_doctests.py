import doctest
import importlib

import pytest

MODULES = ["ib2c.designer.robot_description", "ib2c.runtime.world_description",
           "ib2c.runtime.world_geometry", "ib2c.runtime.readings", "ib2c.runtime.binding",
           "ib2c.runtime.mcap_trace", "ib2c.runtime.backends.pymunk_backend",
           "ib2c.runtime.backends.urdf", "ib2c.designer.loader"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    failures, tried = doctest.testmod(importlib.import_module(name))
    assert tried > 0 and failures == 0
