"""ib2c: design, check, generate and simulate iB2C behaviour networks."""

__version__ = "0.1.0"
