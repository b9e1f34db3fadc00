"""Start-up of `ib2c sim`: loading every library skill imports no scipy, which costs ~0.9 s."""

import subprocess
import sys

HEAVY = ("scipy", "matplotlib")


def test_loading_the_library_skills_imports_no_scipy():
    probe = ("import sys\nfrom ib2c.library import registry\nregistry.load()\n"
             f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))\n"
             "print(len(registry.names()))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout.split("\n")
    assert out[0] == "[]"
    assert int(out[1]) > 60  # every skill is still registered


def test_a_skill_that_needs_scipy_still_gets_it():
    from ib2c.library.navigation.grown_obstacles import dilate_grid

    assert dilate_grid([[False, True, False]], 1.0, 1.0).tolist() == [[True, True, True]]
