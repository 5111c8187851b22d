#!/usr/bin/env bash
# Runs this bundle away from /autograder, the way Gradescope would, on three sample submissions:
# the starter (must score low), a file that does not compile (must score 0 and say why), and the
# reference stage itself (must score full marks). CTest runs it (grade.bundle.gradescope) with
#   test-bundle.sh SOURCE BUILD
# where BUILD is a configured pipetrace build folder (with PIPETRACE_MUTANTS on, so it has the
# slot target pipetrace-slot-gradescope) whose pipetrace is the grader.
set -euo pipefail
src=$1
build=$2
here=$(cd "$(dirname "$0")" && pwd)
stage=$(cat "$here/STAGE")
work=$(mktemp -d "${TMPDIR:-/tmp}/pipetrace-gradescope.XXXXXX")
trap 'rm -rf "$work"' EXIT
export PIPETRACE_SOURCE=$src PIPETRACE_BUILD=$build PIPETRACE_TARGET=pipetrace-slot-gradescope
export PIPETRACE_SLOT=$build/slots/gradescope/$stage.cpp PIPETRACE_GRADER=$build/pipetrace
export PIPETRACE_SKIP_DEPS=1 PIPETRACE_CONFIGURED=1 PIPETRACE_HIDDEN_COUNT=1

"$here/setup.sh"

# submit NAME FILE: runs the autograder on FILE as the submission; $work/NAME.result gets
# "score max first-lines-of-the-tests".
submit() {
  local root=$work/$1
  mkdir -p "$root/submission"
  cp "$2" "$root/submission/$stage.cpp"
  AUTOGRADER_ROOT=$root "$here/run_autograder" >"$work/$1.log" 2>&1 || { cat "$work/$1.log"; exit 1; }
  # Gradescope's format: score, max_score, and tests with name, score, max_score, status, output, visibility.
  node -e '
    const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const need = (o, keys) => keys.forEach(k => { if (!(k in o)) throw new Error("results.json lacks " + k); });
    need(r, ["score", "max_score", "tests"]);
    r.tests.forEach(t => need(t, ["name", "score", "max_score", "status", "output", "visibility"]));
    const sum = r.tests.reduce((s, t) => s + t.score, 0);
    if (Math.abs(sum - r.score) > 1e-9) throw new Error("the tests add up to " + sum + ", not " + r.score);
    console.log(r.score, r.max_score, JSON.stringify(r.tests.map(t => t.output.split("\n")[0])));
  ' "$root/results/results.json" > "$work/$1.result"
}

submit starter "$src/lessons/assignments/$stage/starter.cpp"
read -r score max first < "$work/starter.result"
echo "starter: $score / $max: $first"
awk -v s="$score" -v m="$max" 'BEGIN { exit !(m == 10 && s <= 0.3 * m) }' || { echo "FAIL: the starter should score low"; exit 1; }

printf '#include "pipeline/stages.h"\nthis does not compile;\n' > "$work/broken.cpp"
submit broken "$work/broken.cpp"
read -r score max first < "$work/broken.result"
echo "broken: $score / $max: $first"
[ "$score" = 0 ] && grep -q "did not build" <<<"$first" || { echo "FAIL: a file that does not compile should score 0 and say so"; exit 1; }

submit reference "$src/src/pipeline/$stage.cpp"
read -r score max first < "$work/reference.result"
echo "reference: $score / $max"
[ "$score" = "$max" ] || { echo "FAIL: the reference stage should score full marks"; cat "$work/reference/results/results.json"; exit 1; }
echo "gradescope bundle: starter low, broken 0, reference full marks"
