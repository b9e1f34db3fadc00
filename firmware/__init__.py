"""The C reference firmware of the serial link (`ib2c_firmware.h`, `ib2c_firmware.c`).

Shipped as package data, so `ib2c emulate` and `ib2c.runtime.firmware_binding` find the
sources in an installed ib2c, and a port can copy them from here.
"""
