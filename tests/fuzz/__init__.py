"""A fuzz harness for every file the `ib2c` command reads.

Inputs come from seeded generators (`tests.fuzz.corpus`): mutated fixtures and examples,
schema-shaped documents and random bytes or text. Each runs through the real command line
(`ib2c.cli.main.main`) in a forked worker with a time and memory limit (`tests.fuzz.runner`);
a crash, hang, traceback or exit code outside 0/1/2 is a failure and is saved as a reproducer
(`tests.fuzz.reproducer`). `python -m tests.fuzz --help` runs it; docs/fuzzing.md explains it.
"""
