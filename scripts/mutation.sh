#!/usr/bin/env bash
# Mutation testing of the proof engine, the reference semantics and fusion (tests/README.md).
#
# mutmut names a mutant after its file's path and imports the copy it mutated from mutants/.
# This project maps `ib2c.designer` and its siblings onto top-level folders, so the run happens
# in a staged tree, .build/mutation/, where they sit inside `ib2c/` as their import names say:
# in the project's own layout mutmut would find no mutant its tests reach.
#
# Usage: scripts/mutation.sh [MUTANT-NAME-GLOB...], e.g. 'ib2c.designer.intervals*'. A glob of
# one module family runs only that family's tests (the list below) in .build/mutation/FAMILY/;
# none runs every family in turn, each with its own tests, and says how long each took.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -eq 0 ]; then
    families=("ib2c.designer.intervals*" "ib2c.designer.proofs_fusion*"
        "ib2c.designer.proofs.* ib2c.designer.proofs_hazards* ib2c.designer.proofs_model*"
        "ib2c.designer.smt.*" "ib2c.designer.smt_network*" "ib2c.designer.checks*"
        "ib2c.designer.execution.nodes*" "ib2c.designer.execution.interpreter*"
        "ib2c.library.fusion* ib2c.codegen*")
    for globs in "${families[@]}"; do
        began=$SECONDS
        # shellcheck disable=SC2086  # each entry is a list of globs, split on purpose
        (set -f; bash "$0" $globs)
        echo "mutation: $globs took $(( (SECONDS - began) / 60 )) min $(( (SECONDS - began) % 60 )) s"
    done
    exit 0
fi
proofs="tests/test_proof_precision.py tests/test_proof_soundness.py tests/test_proof_state.py
    tests/test_proof_counterexamples.py tests/test_hazard_soundness.py tests/test_principles.py
    tests/test_proof_model.py
    tests/test_principles_intervals.py"
# Each family has its own folder: mutmut keeps which tests reach which function there.
case "${1:-}" in
    ib2c.designer.intervals*)
        family=intervals tests="tests/test_interval_soundness.py tests/test_principles_intervals.py
            tests/test_proof_precision.py";;
    ib2c.designer.proofs_fusion*) family=fusion_proofs tests="tests/test_principles_fusion.py";;
    # The encoder's and the network model's own tests: every proof test reaches the encoder,
    # and at about ten mutants a minute they would take most of an hour.
    ib2c.designer.smt.*) family=smt tests="tests/test_smt_encoding.py";;
    ib2c.designer.smt_network*)
        family=smt_network tests="tests/test_smt_network.py tests/test_activity_flow.py
            --deselect=tests/test_activity_flow.py::test_the_same_network_gets_the_same_verdicts_twice_in_one_process";;
    # The rules' own tests: each runs one rule on a small network, so a mutant of a rule costs
    # seconds, not the proofs' suites. Left out: checking two 300-behaviour networks three
    # times (verdicts independent of earlier z3 work), minutes per mutant under load.
    ib2c.designer.checks*)
        family=checks tests="tests/test_check_rules.py tests/test_check_rules_flow.py tests/test_activity_flow.py
            tests/test_principles.py --deselect
            tests/test_activity_flow.py::test_the_same_network_gets_the_same_verdicts_twice_in_one_process";;
    ib2c.designer.proofs*) family=proofs tests="$proofs";;
    # The nodes without the generated-code comparisons (a C++ compile per test): their own
    # tests wire vector ports by hand, the interpreter's check the formulas of every kind.
    ib2c.designer.execution.nodes*)
        family=nodes tests="tests/test_execution_nodes.py tests/test_interpreter.py";;
    ib2c.designer.execution*)
        family=execution tests="tests/test_interpreter.py tests/test_equivalence.py
            tests/test_vectors.py tests/test_execution_nodes.py";;
    ib2c.library.fusion* | ib2c.codegen*)
        family=fusion tests="tests/test_principles_fusion.py tests/test_codegen_fusion_runtime.py
            tests/test_codegen_python_inline.py tests/test_codegen_fusion_lines.py
            tests/test_equivalence.py";;
    *) family=all tests="";;
esac
stage="$root/.build/mutation/$family"
mkdir -p "$stage/ib2c"
cp -a "$root/ib2c/." "$stage/ib2c/"
for part in designer runtime codegen library firmware; do
    rm -rf "${stage:?}/ib2c/$part"
    cp -a "$root/$part" "$stage/ib2c/$part"
done
# The C++ tests compile against the headers at library/ and runtime/ of the tree they run in
# (`also_copy` of pyproject.toml brings them into mutants/).
for part in library runtime; do
    rm -rf "${stage:?}/$part"
    mkdir -p "$stage/$part"
    cp -a "$root/$part/cpp" "$stage/$part/cpp"
done
rm -rf "${stage:?}/tests" "${stage:?}/examples"
cp -a "$root/tests" "$root/examples" "$root/pyproject.toml" "$stage/"
if [ -n "$tests" ]; then
    "$root/.venv/bin/python" - "$stage/pyproject.toml" $tests <<'PY'
import re, sys
path, tests = sys.argv[1], sys.argv[2:]
text = open(path).read()
listed = ", ".join(f'"{t}"' for t in tests)
text = re.sub(r"pytest_add_cli_args_test_selection = \[[^\]]*\]",
              f"pytest_add_cli_args_test_selection = [{listed}]", text)
open(path, "w").write(text)
PY
fi
cd "$stage"
# Derandomized hypothesis: a mutant is killed or not, never by an unlucky draw.
export CI=1
nice -n 15 "$root/.venv/bin/mutmut" run --max-children "${JOBS:-2}" "$@" || true
cd "$root"
.venv/bin/python -m tests.mutation_score "$stage/mutants"
