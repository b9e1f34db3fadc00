"""The fuzz harness: it catches every kind of failure, and a fixed-seed run finds none.

The long run is `make fuzz` (docs/fuzzing.md); this one runs a few thousand inputs of a fixed
seed so that a regression in a reader shows up in `make test`.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest

from tests.fuzz import corpus, runner
from tests.fuzz.case import Case, Outcome, failure_class, judge, last_frame
from tests.fuzz.reproducer import read_reproducer, write_reproducers
from tests.fuzz.runner import Limits, run_cases
from tests.fuzz.summary import format_summary, new_failures

SEED = 20_261_218
INPUTS = 2000


def _behave(case: Case) -> int:
    """A stand-in for the command: does what the input's text says."""
    word = case.files["network.yaml"].decode()
    if word == "segv":
        os.kill(os.getpid(), signal.SIGSEGV)
    if word == "hang":
        time.sleep(60)
    while word == "spin":
        pass
    if word == "raise":
        raise ValueError("boom")
    if word == "memory":
        return len(bytearray(1 << 40))
    if word == "arm":
        os.environ["FUZZ_ARMED"] = "1"
    if word == "armed" and os.environ.get("FUZZ_ARMED"):
        os.abort()
    if word.startswith("exit"):
        return int(word[4:])
    print(word)
    return 0


def test_every_failure_kind_is_caught_and_attributed(monkeypatch, tmp_path):
    words = ["ok", "ok", "segv", "ok", "hang", "ok", "raise", "exit3", "memory", "arm", "armed",
             "ok", "exit2", "Traceback (most recent call last)", "spin"]
    cases = [Case("check", "test", {"network.yaml": w.encode()}) for w in words]
    monkeypatch.setattr(runner, "invoke", _behave)
    summary = run_cases(cases.__getitem__, list(range(len(cases))),
                        Limits(timeout=1.0, memory=1 << 31, batch=20, jobs=2))
    found = {f.index: f.outcome for f in summary.failures}
    assert summary.inputs == len(words)
    assert {i: o.kind for i, o in found.items()} == {
        2: "crash", 4: "hang", 6: "traceback", 7: "exit-code", 8: "memory", 10: "crash",
        13: "traceback", 14: "hang"}
    assert found[2].detail == "SIGSEGV" and found[2].alone
    assert found[10].detail == "SIGABRT" and not found[10].alone
    assert "ValueError: boom" in found[6].output
    assert "in _behave" in found[2].output
    assert "in _behave" in found[14].output and "CPU time" in found[14].detail
    assert summary.exit_codes[0] == 7 and summary.exit_codes[2] == 1
    written = write_reproducers(summary.failures, tmp_path, seed=None)
    assert len(written) == len(found)
    replayed = {read_reproducer(p).files["network.yaml"] for p in written}
    assert replayed == {words[i].encode() for i in found}


def test_reproducers_keep_every_byte(tmp_path):
    files = {"network.yaml": b"a: \x00\xff\r\n\xed\xa0\x80", "groups/g.yaml": b"b: 1\n\n\n"}
    case = Case("check", "test", files, ("--format", "json"))
    outcome = Outcome("traceback", 1, 'Traceback (most recent call last)\n  File "x.py", '
                      "line 1, in f\nValueError: \x1b[31m")
    [path] = write_reproducers([runner.Failure(7, case, outcome)], tmp_path, seed=3)
    assert path.name.startswith("crash-traceback-")
    assert read_reproducer(path) == case
    text = path.read_text()
    assert "ValueError" in text and "kind: traceback" in text


def test_judging_and_classes():
    traceback_text = ('Traceback (most recent call last):\n  File "/x/designer/language.py", '
                      "line 3, in number\n    int(x)\nOverflowError: too big\n")
    assert judge(0, "fine") is None and judge(2, "") is None
    assert judge(3, "") == "exit-code" and judge(1, traceback_text) == "traceback"
    assert judge(1, "Traceback (most recent call last):\nMemoryError") == "memory"
    assert last_frame(traceback_text) == ("designer/language.py", "number")
    case = Case("check", "test", {})
    assert failure_class(case, Outcome("traceback", 1, traceback_text)) == \
        "traceback:OverflowError:designer/language.py:number"


def test_inputs_are_reproducible_from_seed_and_index():
    assert corpus.case_at(5, 17) == corpus.case_at(5, 17)
    generators = {corpus.case_at(5, i).generator for i in range(400)}
    assert {"mutate.check", "structured.check", "structured.robot", "structured.world",
            "structured.trace", "noise.bytes.check"} <= generators


def test_a_fixed_seed_run_has_no_failure(tmp_path):
    summary = run_cases(lambda i: corpus.case_at(SEED, i), list(range(INPUTS)),
                        Limits(timeout=3.0, jobs=2))
    print(format_summary(summary))
    assert summary.inputs == INPUTS
    written = write_reproducers(summary.failures, Path("out/fuzz"), SEED)
    unexpected = new_failures(summary.failures)
    assert not unexpected, format_summary(summary) + f"\nreproducers: {written}"
    if summary.failures:
        pytest.xfail(f"{len(summary.failures)} failures of open classes (tests/fuzz/known.py)")
