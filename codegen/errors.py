"""The one error of code generation."""


class CodegenError(Exception):
    """The network cannot be generated for the chosen target (the message says why)."""
