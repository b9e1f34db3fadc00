#!/usr/bin/env bash
# Mutation testing of the proof engine, the reference semantics and fusion (tests/README.md).
#
# mutmut names a mutant after its file's path and imports the copy it mutated from mutants/.
# This project maps `ib2c.designer` and its siblings onto top-level folders, so the run happens
# in a staged tree, .build/mutation/, where they sit inside `ib2c/` as their import names say:
# in the project's own layout mutmut would find no mutant its tests reach.
#
# Usage: scripts/mutation.sh [MUTANT-NAME-GLOB ...], e.g. 'ib2c.designer.intervals*'.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
stage="$root/.build/mutation"
mkdir -p "$stage/ib2c"
cp -a "$root/ib2c/." "$stage/ib2c/"
for part in designer runtime codegen library firmware; do
    rm -rf "${stage:?}/ib2c/$part"
    cp -a "$root/$part" "$stage/ib2c/$part"
done
rm -rf "${stage:?}/tests" "${stage:?}/examples"
cp -a "$root/tests" "$root/examples" "$root/pyproject.toml" "$stage/"
cd "$stage"
# Derandomized hypothesis: a mutant is killed or not, never by an unlucky draw.
export CI=1
nice -n 15 "$root/.venv/bin/mutmut" run --max-children "${JOBS:-2}" "$@" || true
"$root/.venv/bin/python" -m tests.mutation_score mutants
