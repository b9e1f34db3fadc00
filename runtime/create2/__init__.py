"""The iRobot Create 2 behind its Open Interface (OI): codec, host backend and an emulator.

- `oi_codec`: opcodes, sensor packet ids and sizes, big-endian decoding, the stream frame
  (header 19, length, checksum) and its resynchronising parser.
- `create2_backend`: `ib2c run --protocol create2`, the simulator-backend interface over the OI.
- `emulator`: an OI on a pseudo-terminal, following the published specification, for tests and
  for a first run without the robot (`python -m ib2c.runtime.create2.emulator`).

The facts come from the *iRobot Create 2 Open Interface (OI) Specification based on the iRobot
Roomba 600* (August 2016); `docs/create2.md` tells how to wire and first run a robot.
"""
