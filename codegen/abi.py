"""The runtime ABI the generated C++ is written for, apart from the generator that writes it.

The compiled controller's loader (`ib2c.runtime.compiled_controller`) compares a cached
library's ABI with this one without importing the code generator.
"""

ABI_VERSION = 3
"""The runtime ABI generated code is written for: `IB2C_ABI_VERSION` of `ib2c/abi.hpp`, which
the header static_asserts and `PREFIX_abi_version()` returns (3: output members named as the
YAML outputs, before `out_NAME`)."""
