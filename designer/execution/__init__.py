"""The reference semantics of the IR: the interpreter that runs a network cycle by cycle.

It lives with the IR, below everything that runs networks (`ib2c.runtime`: the simulation
loop, backends, traces) and below the design checks that replay a network on sampled inputs
(`ib2c.designer.checks.activity_flow`), so both depend on it and it on neither.
"""
