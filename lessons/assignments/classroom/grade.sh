#!/usr/bin/env bash
# GitHub Classroom's autograding (issue 5): .github/workflows/classroom.yml calls this.
#   grade.sh run          build pipetrace with the student's stage, make the scenes, grade it
#                         against the reference; the reports go to $PIPETRACE_OUT (report.txt,
#                         report.json, junit.xml). Exit 0 at full marks, 1 otherwise.
#   grade.sh part CHECK   after `run`: exit 0 iff CHECK (e.g. raster.coverage) got full marks,
#                         printing what the grader said about it.
# The student's file is lessons/assignments/STAGE/STAGE.cpp in their repository (a copy of
# pipetrace; they start it from starter.cpp beside it). The scenes are made by `pipetrace gen`
# from a fixed seed: in a student's repository nothing is hidden, so this is feedback while they
# work; Gradescope's bundle (../gradescope) grades on hidden scenes.
#
# Everything can be changed through the environment (a test runs it away from a repository):
#   PIPETRACE_STAGE       the stage (default: the file STAGE beside this script)
#   PIPETRACE_SOURCE      the pipetrace tree (default: the repository this script is in)
#   PIPETRACE_SUBMISSION  the student's file (default: lessons/assignments/STAGE/STAGE.cpp)
#   PIPETRACE_BUILD       the build folder (default: $PIPETRACE_SOURCE/build-classroom)
#   PIPETRACE_OUT         where the reports go (default: $PIPETRACE_BUILD/classroom-grade)
#   PIPETRACE_TARGET, PIPETRACE_SLOT, PIPETRACE_GRADER: a build folder configured already with a
#     slot (the submission is copied into PIPETRACE_SLOT and PIPETRACE_TARGET rebuilt, graded by
#     PIPETRACE_GRADER); by default the build folder is configured here with
#     PIPETRACE_STUDENT_STAGE, and pipetrace-reference grades build/pipetrace
#   PIPETRACE_SCENES      how many generated scenes of each difficulty, medium and hard (default 2)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
stage=${PIPETRACE_STAGE:-$(cat "$here/STAGE")}
src=${PIPETRACE_SOURCE:-$(cd "$here/../../.." && pwd)}
submission=${PIPETRACE_SUBMISSION:-$src/lessons/assignments/$stage/$stage.cpp}
build=${PIPETRACE_BUILD:-$src/build-classroom}
out=${PIPETRACE_OUT:-$build/classroom-grade}

case "${1:-}" in
  part)
    check=${2:?usage: grade.sh part CHECK}
    [ -f "$out/report.txt" ] || { echo "grade.sh part: no report in $out: run 'grade.sh run' first"; exit 2; }
    # The score lines of the text report: "  CHECK  SCORE / MAX  (N of M scenes)".
    line=$(awk -v id="$check" '$1 == id && $3 == "/" { print }' "$out/report.txt")
    [ -n "$line" ] || { echo "grade.sh part: $check is not a part of the $stage assignment"; exit 2; }
    echo "$line"
    grep -E "^  $check " "$out/report.txt" | grep -v ' / ' | grep -v ' pass ' || true
    awk -v id="$check" '$1 == id && $3 == "/" { exit ($2 == $4) ? 0 : 1 }' "$out/report.txt"
    exit $?
    ;;
  run) ;;
  *) echo "usage: grade.sh run | grade.sh part CHECK"; exit 2 ;;
esac

mkdir -p "$out"
rm -f "$out"/report.txt "$out"/report.json "$out"/junit.xml
if [ -n "${PIPETRACE_SLOT:-}" ]; then
  target=${PIPETRACE_TARGET:?PIPETRACE_SLOT needs PIPETRACE_TARGET}
  grader=${PIPETRACE_GRADER:?PIPETRACE_SLOT needs PIPETRACE_GRADER}
  slot=$PIPETRACE_SLOT
else
  target=pipetrace
  grader=$build/pipetrace-reference
  slot=$submission
fi
reports=(--text "$out/report.txt" --json "$out/report.json" --junit "$out/junit.xml")

if [ ! -f "$submission" ]; then
  echo "error: $submission: no such file; copy lessons/assignments/$stage/starter.cpp there and work in it" > "$out/build.log"
  [ -x "$grader" ] && "$grader" grade --build-log "$out/build.log" --stage "$stage" "${reports[@]}" -o /dev/null
  cat "$out/build.log"
  exit 1
fi
if [ -n "${PIPETRACE_SLOT:-}" ]; then
  cmp -s "$submission" "$slot" || cp "$submission" "$slot"
else
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPIPETRACE_MUTANTS=OFF \
    -DPIPETRACE_STUDENT_STAGE="$stage" -DPIPETRACE_STUDENT_FILE="$submission" > "$out/configure.log" 2>&1 \
    || { cat "$out/configure.log"; exit 1; }
  cmake --build "$build" -j"$(nproc)" --target pipetrace-reference > "$out/reference.log" 2>&1 \
    || { cat "$out/reference.log"; exit 1; }
fi
if ! cmake --build "$build" -j"$(nproc)" --target "$target" > "$out/build.log" 2>&1; then
  "$grader" grade --build-log "$out/build.log" --stage "$stage" "${reports[@]}" -o /dev/null
  cat "$out/report.txt"
  exit 1
fi

scenes=$out/scenes
rm -rf "$scenes"
mkdir -p "$scenes"
cp "$src/lessons/01-pipeline/scene.json" "$scenes/lesson-01.json"
"$grader" gen --seed 500 --count "${PIPETRACE_SCENES:-2}" --difficulty medium -o "$scenes" >/dev/null
"$grader" gen --seed 600 --count "${PIPETRACE_SCENES:-2}" --difficulty hard -o "$scenes" >/dev/null
"$grader" grade --scenes "$scenes" --submission-binary "$build/$target" --stage "$stage" --timeout 60 \
  "${reports[@]}" -o /dev/null
status=$?
cat "$out/report.txt" 2>/dev/null
[ $status -eq 0 ] || exit 1
# Full marks: every part's score equals its maximum.
awk '$3 == "/" && $2 != $4 { bad = 1 } END { exit bad }' "$out/report.txt"
