#!/usr/bin/env bash
# The student kit's test (issue 16). For one stage, on the kit build/kits/STAGE (the target
# pipetrace-kit-STAGE wrote it), copied away from the build folder:
#   - it holds no reference source of the stage: no file equal to src/pipeline/STAGE.cpp, and no
#     line of it that the starter does not also have;
#   - its library defines none of the symbols the reference stage's object defines, nor the
#     stage's helpers (shade: pt::reflect), and the reference binary has no symbol table;
#   - built with the reference stage file as the student's, ./grade.sh gives full marks; built
#     with the starter, it does not, and the starter runs (its first divergence at its own stage);
#   - a file that calls the helper the kit hides does not build (shade: reflect; cull: Newell).
#   test-kit.sh STAGE SOURCE BUILD
set -euo pipefail
stage=$1
src=$2
build=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/pipetrace-kit.XXXXXX")
trap 'rm -rf "$work"' EXIT
# Passable, not listable: run as root, the grader runs the built pipetrace as nobody, who must
# reach it.
chmod 0711 "$work"
fail() { echo "FAIL ($stage kit): $*"; exit 1; }

[ -d "$build/kits/$stage" ] || fail "$build/kits/$stage does not exist (cmake --build $build --target pipetrace-kit-$stage)"
cp -r "$build/kits/$stage" "$work/kit"
kit=$work/kit
reference=$src/src/pipeline/$stage.cpp

# No reference source: compare every text file of the kit with the reference stage, line by line.
while IFS= read -r -d '' f; do
  cmp -s "$f" "$reference" && fail "${f#$kit/} is the reference $stage.cpp"
done < <(find "$kit" -type f -print0)
# The reference's lines the starter lacks (longer than 30 characters, so no brace or common call).
grep -vxF -f "$src/lessons/assignments/$stage/starter.cpp" "$reference" | awk 'length($0) > 30' | sort -u > "$work/answer-lines"
[ -s "$work/answer-lines" ] || fail "no line of the reference tells it from the starter: the test cannot check anything"
if grep -rlxF -f "$work/answer-lines" --exclude-dir=web "$kit" > "$work/leaks"; then
  fail "these kit files hold lines of the reference $stage.cpp: $(tr '\n' ' ' < "$work/leaks")"
fi
echo "no reference source: $(wc -l < "$work/answer-lines") lines of the reference $stage.cpp, none in the kit"

# pipetrace export finds the viewer's one-file template in kit/web, as pipetrace view finds the viewer.
cmp -s "$kit/web/viewer-export.html" "$build/viewer-export.html" || fail "the kit's web/ lacks the build's viewer-export.html"

# No symbol that computes the stage: the reference object's strong definitions, and the helpers.
object=$(find "$build/CMakeFiles/pipetrace_core.dir" -path "*/src/pipeline/$stage.cpp.o" | head -1)
[ -f "$object" ] || fail "no object of the reference $stage.cpp in $build"
nm --defined-only -g "$object" | awk '$2 ~ /^[TDBR]$/ { print $3 }' | sort -u > "$work/stage-symbols"
[ -s "$work/stage-symbols" ] || fail "the reference $stage.cpp's object defines no symbol: the test cannot check anything"
helpers=()
[ "$stage" = shade ] && helpers=(_ZN2pt7reflect)
[ "$stage" = cull ] && helpers=(_ZN2pt13newell_normal)
nm --defined-only -g "$kit/lib/libpipetrace-$stage.a" 2>/dev/null | awk '$2 ~ /^[TDBRW]$/ { print $3 }' | sort -u > "$work/lib-symbols"
[ -s "$work/lib-symbols" ] || fail "the kit's library defines nothing: nm cannot read it"
common=$(comm -12 "$work/stage-symbols" "$work/lib-symbols" | head -5)
[ -z "$common" ] || fail "the kit's library defines the reference stage's symbols: $common"
for h in "${helpers[@]}"; do
  ! grep -q "^$h" "$work/lib-symbols" || fail "the kit's library exports the stage's helper $h"
done
nm "$kit/bin/pipetrace-reference" 2>&1 | grep -q "no symbols" || fail "bin/pipetrace-reference has a symbol table"
echo "no symbol: $(wc -l < "$work/stage-symbols") symbols of the reference $stage stage, none in the library${helpers:+, nor ${helpers[*]}}; the reference binary is stripped"

# grade FILE: builds the kit with FILE as the student's stage and grades it; prints the score line.
grade() {
  rm -rf "$kit/build"
  cp "$1" "$kit/$stage.cpp"
  local status=0
  PIPETRACE_SCENES=1 "$kit/grade.sh" run > "$work/grade.log" 2>&1 || status=$?
  grep '^score:' "$kit/build/grade/report.txt" || { cat "$work/grade.log"; fail "no score for $1"; }
  return $status
}
# The stage's graded work is the reference's stage file, and for shade also E24's reflect(),
# which the library hides: the student writes both.
answer=$reference
if [ "$stage" = shade ]; then cat "$src/src/pipeline/reflection.cpp" "$reference" > "$work/answer.cpp"; answer=$work/answer.cpp; fi
# GitHub Classroom's workflow: one test per part of the rubric, worth the part's points, each
# running ./grade.sh part CHECK (the commands are taken from the workflow itself).
yml=$kit/.github/workflows/classroom.yml
mapfile -t parts < <(sed -n 's/^ *command: \.\/grade\.sh part \(.*\)$/\1/p' "$yml")
total=$(awk '/max-score:/ { s += $2 } END { print s }' "$yml")
[ "${#parts[@]}" -gt 0 ] && [ "$total" = 10 ] || fail "$yml: ${#parts[@]} parts worth $total points, expected 10"
grade "$answer" || { cat "$work/grade.log"; fail "the reference $stage.cpp, built from the kit, is not given full marks"; }
for p in "${parts[@]}"; do
  [ "${p%%.*}" = "$stage" ] || fail "$yml grades $p, not a part of $stage"
  "$kit/grade.sh" part "$p" > /dev/null || fail "the reference fails the workflow's part $p"
  want=$(awk -v id="$p" '$1 == id && $3 == "/" { print $4 }' "$kit/build/grade/report.txt")
  got=$(grep -A6 "command: ./grade.sh part $p\$" "$yml" | awk '/max-score:/ { print $2; exit }')
  [ "$want" = "$got" ] || fail "$yml gives $p $got points, the grader $want"
done
echo "workflow: ${#parts[@]} parts worth 10 points, each passed by the reference (${parts[*]})"
if grade "$src/lessons/assignments/$stage/starter.cpp"; then fail "the starter, built from the kit, is given full marks"; fi
# It runs: its first divergence is at its own stage, not a crash or a hang before it.
if ! grep -q "FIRST DIVERGENCE $stage: " "$kit/build/grade/report.txt"; then
  grep "FIRST DIVERGENCE" "$kit/build/grade/report.txt" || true
  fail "the starter, built from the kit, does not reach its own stage"
fi
failed=0
for p in "${parts[@]}"; do "$kit/grade.sh" part "$p" > /dev/null || failed=$((failed + 1)); done
[ $failed -gt 0 ] || fail "the starter passes every part of the workflow"
echo "starter: fails $failed of the workflow's ${#parts[@]} parts"

# The hidden helper cannot be called: the file that does does not build.
case "$stage" in
  shade) call='const pt::Reflection n = pt::reflect(pt::Scene{}, pt::Material{}, pt::dvec3(0.0), pt::dvec3(0, 0, 1), pt::dvec3(0, 0, 1));'
         head=$'#include "pipeline/reflection.h"' ;;
  cull) call='const pt::dvec3 n = pt::newell_normal(std::vector<pt::dvec3>{});'
        head=$'#include <vector>\n#include "scene/transforms.h"' ;;
  *) call= ;;
esac
if [ -n "$call" ]; then
  { printf '%s\n' "$head"; cat "$src/lessons/assignments/$stage/starter.cpp";
    printf 'namespace { const bool cheated = [] { %s (void)n; return true; }(); }\n' "$call"; } > "$work/cheat.cpp"
  if grade "$work/cheat.cpp" > /dev/null; then fail "a $stage.cpp that calls the hidden helper builds"; fi
  grep -qE "undefined reference to .pt::reflect|newell_normal.* (is not a member|was not declared)" "$kit/build/grade/build.log" ||
    { cat "$kit/build/grade/build.log"; fail "the file that calls the hidden helper failed, but not for that reason"; }
  echo "hidden helper: a $stage.cpp that calls it does not build ($(grep -m1 -oE "undefined reference to .pt::reflect|newell_normal.* (is not a member|was not declared)[^;]*" "$kit/build/grade/build.log"))"
fi
# A kit laid out with a course config (PIPETRACE_KIT_COURSE) scores with its points and partial
# credit, in grade.sh and in the workflow, and carries none of its scene sets.
if [ "$stage" = clip ]; then
  cat > "$work/course.json" <<'JSON'
{"pipetrace_course": 1, "assignments": {"clip": {
  "parts": {"clip.crossings": {"points": 4, "partial_credit": "all_or_nothing"}, "clip.output": {"points": 3}},
  "hidden": {"generate": [{"seed": 4242, "count": 2, "difficulty": "hard"}], "visibility": "hidden"},
  "visible": {"generate": [{"seed": 31, "difficulty": "hard"}]}}}}
JSON
  compiler=$(sed -n 's/^compiler: \([^ ]*\) \([^ ]*\) .*/\1;\2/p' "$kit/PLATFORM")
  cmake -DSTAGE=clip -DSOURCE="$src" -DLIB="$build/kit-work/clip/libpipetrace-clip.a" -DREFERENCE="$build/pipetrace" -DIMAGES="$build/libpipetrace_images.so" -DOUT="$work/course-kit" \
        -DOBJCOPY=objcopy -DHEADERS_LEFT_OUT= "-DLESSONS=01-pipeline;05-clipping" -DCXX_ID="${compiler%;*}" -DCXX_VERSION="${compiler#*;}" \
        -DARCH="$(uname -m)" -DVERSION=0 -DTRACING=1 -DCOURSE="$work/course.json" -P "$src/lessons/assignments/kit/layout.cmake" > "$work/layout.log" 2>&1 ||
    { cat "$work/layout.log"; fail "the kit with a course config was not laid out"; }
  ! grep -qE '"(hidden|visible|generate)"|4242' "$work/course-kit/course.json" || fail "the kit's course.json carries the course's scene sets"
  yml=$work/course-kit/.github/workflows/classroom.yml
  got=$(sed -n 's/^ *command: \.\/grade\.sh part \(.*\)$/\1/p' "$yml" | tr '\n' ' ')
  [ "$got" = "clip.crossings clip.output " ] || fail "the workflow of the kit with a course config grades: $got"
  [ "$(awk '/max-score:/ { s += $2 } END { print s }' "$yml")" = 7 ] || fail "the workflow of the kit with a course config is not worth 7 points"
  cp "$reference" "$work/course-kit/clip.cpp"
  PIPETRACE_SCENES=1 "$work/course-kit/grade.sh" run > "$work/course-grade.log" 2>&1 || { cat "$work/course-grade.log"; fail "the reference does not pass with the course config"; }
  grep -q '^score: 7 / 7' "$work/course-kit/build/grade/report.txt" || fail "the reference's score with the course config: $(grep '^score:' "$work/course-kit/build/grade/report.txt")"
  echo "course config: the kit's workflow and grade.sh score clip.crossings (4, all or nothing) and clip.output (3): the reference 7 / 7"
fi
echo "$stage kit: reference full marks, starter not, nothing of the stage inside"
