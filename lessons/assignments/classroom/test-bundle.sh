#!/usr/bin/env bash
# Runs the GitHub Classroom workflow's commands away from GitHub, on two sample submissions: the
# reference stage itself (every part full marks) and the starter (the run fails, and so does the
# coverage part). The commands are taken from .github/workflows/classroom.yml itself, and their
# max-score must add up to the assignment's 10 points. CTest runs it (grade.bundle.classroom) with
#   test-bundle.sh SOURCE BUILD
# where BUILD is a configured pipetrace build folder with the slot target pipetrace-slot-classroom.
set -euo pipefail
src=$1
build=$2
here=$(cd "$(dirname "$0")" && pwd)
stage=$(cat "$here/STAGE")
yml=$here/.github/workflows/classroom.yml
work=$(mktemp -d "${TMPDIR:-/tmp}/pipetrace-classroom.XXXXXX")
trap 'rm -rf "$work"' EXIT
export PIPETRACE_SOURCE=$src PIPETRACE_BUILD=$build PIPETRACE_TARGET=pipetrace-slot-classroom
export PIPETRACE_SLOT=$build/slots/classroom/$stage.cpp PIPETRACE_GRADER=$build/pipetrace
export PIPETRACE_OUT=$work/out PIPETRACE_SCENES=1 PIPETRACE_SUBMISSION=$work/$stage.cpp

mapfile -t parts < <(sed -n 's/^ *command: lessons\/assignments\/classroom\/grade.sh part \(.*\)$/\1/p' "$yml")
total=$(awk '/max-score:/ { s += $2 } END { print s }' "$yml")
[ "${#parts[@]}" -gt 0 ] && [ "$total" = 10 ] || { echo "FAIL: $yml: ${#parts[@]} parts worth $total points, expected 10"; exit 1; }
grep -q "command: lessons/assignments/classroom/grade.sh part $stage\." "$yml" || { echo "FAIL: $yml does not grade the $stage stage"; exit 1; }

cp "$src/src/pipeline/$stage.cpp" "$work/$stage.cpp"
"$here/grade.sh" run >"$work/reference.log" 2>&1 || { cat "$work/reference.log"; echo "FAIL: the reference stage should pass"; exit 1; }
for p in "${parts[@]}"; do
  "$here/grade.sh" part "$p" >/dev/null || { echo "FAIL: the reference stage fails $p"; exit 1; }
done
echo "reference: every part passes (${parts[*]})"

cp "$src/lessons/assignments/$stage/starter.cpp" "$work/$stage.cpp"
if "$here/grade.sh" run >"$work/starter.log" 2>&1; then cat "$work/starter.log"; echo "FAIL: the starter should not pass"; exit 1; fi
if "$here/grade.sh" part "$stage.coverage" >"$work/part.log"; then echo "FAIL: the starter passes $stage.coverage"; exit 1; fi
echo "starter: fails ($(grep '^score:' "$work/out/report.txt")): $(head -1 "$work/part.log")"
echo "classroom workflow: reference full marks, starter low"
