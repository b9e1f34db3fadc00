"""Write the behaviour skills' shared vectors in the format of `tests/skill_vectors.py`.

The expected values are those of `behaviours.json` (derived from the book's formulas, checked
directly against the Python and C++ classes by `tests/test_behaviour_skills.py`). Each of its
cases becomes a one-step case: the behaviour is stimulated with the case's activation and not
inhibited, so ι is that activation; the outputs are the transfer function's, the activity and
the target rating.

Run: `python -m tests.vectors.make_behaviour_skill_vectors` (add `--check` to compare only).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from freshness import is_fresh  # beside this script

from ib2c.library import registry

HERE = Path(__file__).resolve().parent


def skill_files() -> dict[str, str]:
    """File name → text of every behaviour skill's vector file."""
    source = json.loads((HERE / "behaviours.json").read_text(encoding="utf-8"))
    by_skill: dict[str, list[dict]] = {}
    for index, case in enumerate(source["cases"]):
        signature = registry.signature(case["skill"])
        inputs = dict(zip(signature.input_names, case["inputs"], strict=True))
        inputs["stimulation"] = case["iota"]
        outputs = dict(zip(signature.output_names, case["outputs"], strict=True))
        outputs["activity"] = case["activity"]
        outputs["target_rating"] = case["rating"]
        by_skill.setdefault(case["skill"], []).append({
            "name": f"behaviours.json case {index}",
            "params": case["params"], "dt": 0.02,
            "steps": [{"inputs": inputs, "outputs": outputs}]})
    return {f"{skill}.json": json.dumps({
        "skill": skill,
        "source": "tests/vectors/behaviours.json (the book's formulas, §8.3.1 and the "
                  "skills' docs); one step per case, stimulated with the case's activation",
        "cases": cases}, indent=1) + "\n" for skill, cases in sorted(by_skill.items())}


def main(argv: list[str]) -> int:
    """Write (or with `--check` compare) the files under `skills/`."""
    target = HERE / "skills"
    target.mkdir(exist_ok=True)
    stale = []
    for name, text in skill_files().items():
        path = target / name
        if "--check" in argv:
            if not is_fresh(path, text):
                stale.append(name)
        else:
            path.write_text(text, encoding="utf-8")
    if stale:
        print("out of date: " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
