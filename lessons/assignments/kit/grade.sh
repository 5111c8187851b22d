#!/usr/bin/env bash
# Builds your pipetrace and grades your stage against the reference, as GitHub Classroom does
# (.github/workflows/classroom.yml runs exactly this).
#   ./grade.sh run          build (unless --no-build), make the scenes, grade; the reports go to
#                           build/grade/ (report.txt, report.json, junit.xml). Exit 0 at full marks.
#   ./grade.sh part CHECK   after `run`: exit 0 iff CHECK (e.g. clip.crossings) got full marks,
#                           printing what the grader said about it.
# The scenes are the lesson scene and scenes `gen` makes from fixed seeds: nothing here is
# hidden, so this is feedback while you work. The course's grader may use other scenes.
# Environment: PIPETRACE_SUBMISSION (your file, default STAGE.cpp beside this script),
# PIPETRACE_BUILD (default build/ beside it), PIPETRACE_SCENES (scenes of each difficulty, default 2).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
stage=$(sed -n 's/^pipetrace .* student kit for the \([a-z]*\) assignment$/\1/p' "$here/PLATFORM")
[ -n "$stage" ] || { echo "grade.sh: $here/PLATFORM does not name the kit's stage"; exit 2; }
submission=${PIPETRACE_SUBMISSION:-$here/$stage.cpp}
build=${PIPETRACE_BUILD:-$here/build}
out=$build/grade
grader=$here/bin/pipetrace-reference

case "${1:-}" in
  part)
    check=${2:?usage: grade.sh part CHECK}
    [ -f "$out/report.txt" ] || { echo "grade.sh part: no report in $out: run './grade.sh run' first"; exit 2; }
    # The score lines of the text report: "  CHECK  SCORE / MAX  (N of M scenes)".
    line=$(awk -v id="$check" '$1 == id && $3 == "/" { print }' "$out/report.txt")
    [ -n "$line" ] || { echo "grade.sh part: $check is not a part of the $stage assignment"; exit 2; }
    echo "$line"
    grep -E "^  $check " "$out/report.txt" | grep -v ' / ' | grep -v ' pass ' || true
    awk -v id="$check" '$1 == id && $3 == "/" { exit ($2 == $4) ? 0 : 1 }' "$out/report.txt"
    exit $?
    ;;
  run) ;;
  *) echo "usage: grade.sh run [--no-build] | grade.sh part CHECK"; exit 2 ;;
esac

mkdir -p "$out"
rm -f "$out"/report.txt "$out"/report.json "$out"/junit.xml
reports=(--text "$out/report.txt" --json "$out/report.json" --junit "$out/junit.xml")
# The course's points, partial credit and tolerances, when the kit carries them (course.json).
[ -f "$here/course.json" ] && reports+=(--config "$here/course.json")
if [ "${2:-}" != --no-build ]; then
  built=false
  if [ ! -f "$submission" ]; then
    echo "error: $submission: no such file; copy lessons/assignments/$stage/starter.cpp there and work in it" > "$out/build.log"
  elif cmake -S "$here" -B "$build" -DSTUDENT_FILE="$submission" > "$out/build.log" 2>&1 &&
       cmake --build "$build" -j"$(nproc)" >> "$out/build.log" 2>&1; then
    built=true
  fi
  if ! $built; then
    "$grader" grade --build-log "$out/build.log" --stage "$stage" "${reports[@]}" -o /dev/null
    cat "$out/report.txt"
    exit 1
  fi
fi

scenes=$out/scenes
rm -rf "$scenes"
mkdir -p "$scenes"
cp "$here/lessons/01-pipeline/scene.json" "$scenes/lesson-01.json"
"$grader" gen --seed 500 --count "${PIPETRACE_SCENES:-2}" --difficulty medium -o "$scenes" >/dev/null
"$grader" gen --seed 600 --count "${PIPETRACE_SCENES:-2}" --difficulty hard -o "$scenes" >/dev/null
"$grader" grade --scenes "$scenes" --submission-binary "$build/pipetrace" --batch --stage "$stage" --timeout 60 \
  "${reports[@]}" -o /dev/null
status=$?
cat "$out/report.txt" 2>/dev/null
[ $status -eq 0 ] || exit 1
# Full marks: every part's score equals its maximum.
awk '$3 == "/" && $2 != $4 { bad = 1 } END { exit bad }' "$out/report.txt"
