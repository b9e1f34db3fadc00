"""Simultaneous localization and mapping (book ch. 6): scan matching, loop closing, FastSLAM.

Plain library code (numpy, scipy), no I/O; the loop-side parts are registered as `sensing:`
skills in the `skills_*` modules of this package.
"""
