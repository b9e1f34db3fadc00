"""`python -m ib2c`."""

from ib2c.cli.main import script

script()
