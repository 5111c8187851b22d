#!/usr/bin/env bash
# The mutation test (issue 5). Each tests/mutants/NN-STAGE-what.patch plants one classic bug in
# today's reference stage src/pipeline/STAGE.cpp (applied at configure time, src/grade/grade.cmake),
# built as a submission (pipetrace-mutant-NN-STAGE-what, by the target pipetrace_mutants); a
# patch that no longer applies leaves its mutant unbuilt, and this run fails naming it. The
# grader must catch every one at its own stage: on some scene the first
# divergence is "STAGE: ..." (one line), no scene's is at another stage, the score is below
# full marks, and the first divergence is diagnosed as the bug (the table below). The reference
# itself, graded as a submission, must score full marks in every stage, and the starters the
# bundles' test does not build must run (the first divergence at their own stage) and score low.
#   run.sh PIPETRACE BUILD_DIR
# Prints a table: each mutant, where it was caught and why, its score; and the time taken.
set -euo pipefail
pipetrace=$1
build=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/pipetrace-mutants.XXXXXX")
trap 'rm -rf "$work"' EXIT
start=$(date +%s.%N)

# One scene, a hard generated one: it has every case a classic bug needs to show (polygons
# across the side planes and the near plane with a corner behind the eye, edges through pixel
# centres for the fill rule, a polygon drawn twice at the same depth, tilted polygons, lights).
# Each more scene would cost every one of the 16 runs another start of the submission.
mkdir -p "$work/scenes"
"$pipetrace" gen --seed 1 --difficulty hard -o "$work/scenes/hard-1.json" >/dev/null

# grade BINARY [STAGE]: the text report in $work/report.txt, "score max" in $work/score.
grade() {
  local stage_args=()
  [ -n "${2:-}" ] && stage_args=(--stage "$2")
  if ! "$pipetrace" grade --scenes "$work/scenes" --submission-binary "$1" "${stage_args[@]}" --timeout 120 \
      -o "$work/report.txt" >/dev/null 2>"$work/stderr.txt"; then
    echo "FAIL: the grader itself failed on $1:" >&2
    cat "$work/stderr.txt" >&2
    exit 1
  fi
  awk '/^score: / { print $2, $4 }' "$work/report.txt" > "$work/score"
}
failed=0

grade "$pipetrace"
read -r got max < "$work/score"
if [ "$got" != "$max" ]; then
  echo "FAIL: the reference, graded as a submission, scores $got / $max"
  cat "$work/report.txt"
  failed=1
else
  echo "reference: $got / $max (every stage's rubric), no divergence"
fi

# The diagnosis each planted bug's first divergence must get (src/grade/diagnose.cpp: the
# sentence after the dash), as a part of it: the bug its patch header names, in the equation's words.
declare -A diagnosis=(
  [01-cull-flipped-winding]="Np is turned round: the winding is flipped"
  [02-clip-after-divide]="these are the clip coordinates divided by w = "
  [03-clip-wrong-t]="measured from the edge's outside end; E13's t = b0 / (b0 - b1) runs from the inside end"
  [04-screen-y-not-flipped]="y is not flipped; E15's py = (1 - ys)/2 H"
  [05-raster-span-end-off-by-one]="is right of your xend = "
  [06-raster-fill-rule]="(the top-left rule: a centre on the left edge is in, one on the right edge out)"
  [07-depth-cleared-to-zero]="E19 clears the z-buffer to 1, the far plane, not 0"
  [08-depth-less-equal]="z = Z: on a tie E19 keeps the fragment already there"
  [09-depth-perspective-correct]="weighted by 1/ze, as E26 weights colours"
  [10-shade-light-reversed]="L is turned round: E24's L is the unit vector from the surface point towards the light"
  [11-shade-phong-not-normalised]=": E22 normalises the interpolated normal before E24"
)

printf '\n%-34s %-7s %-6s %s\n' "mutant" "caught" "score" "first divergence (one scene's)"
: > "$work/firsts.txt"
caught=0
total=0
for file in "$src"/tests/mutants/[0-9][0-9]-*.patch; do
  name=$(basename "$file" .patch)
  stage=$(sed -E 's/^[0-9]+-([a-z]+)-.*/\1/' <<<"$name")
  total=$((total + 1))
  if [ ! -x "$build/pipetrace-mutant-$name" ]; then
    printf '%-34s %-7s %-6s %s\n' "$name" "-" "-" "(not built)"
    echo "FAIL: mutant $name: no binary $build/pipetrace-mutant-$name: tests/mutants/$name.patch no longer applies to src/pipeline/$stage.cpp (see CMake's warning) or was not built; re-make it: plant the bug in today's src/pipeline/$stage.cpp and \`diff -u\` it"
    failed=1
    continue
  fi
  grade "$build/pipetrace-mutant-$name" "$stage"
  read -r got max < "$work/score"
  firsts=$(sed -n 's/^scene [^:]*: FIRST DIVERGENCE //p' "$work/report.txt")
  at=$(sed -E 's/^([a-z]+):.*/\1/' <<<"$firsts" | sort -u | tr '\n' ' ' | sed 's/ $//')
  one=$(head -1 <<<"$firsts")
  echo "$firsts" >> "$work/firsts.txt"
  printf '%-34s %-7s %-6s %s\n' "$name" "${at:-no}" "$got/$max" "$one"
  if [ "$at" != "$stage" ] || [ "$got" = "$max" ] || [ "$(wc -l <<<"$one")" != 1 ]; then
    echo "FAIL: $name must be caught at $stage (and only there), below full marks"
    cat "$work/report.txt"
    failed=1
  else
    caught=$((caught + 1))
  fi
  want=${diagnosis[$name]:-}
  if [ -z "$want" ]; then
    echo "FAIL: $name has no expected diagnosis in tests/mutants/run.sh's table: add the part of the sentence its bug must get"
    failed=1
  elif ! grep -qF -- " — " <<<"$one" || ! grep -qF -- "$want" <<<"${one#* — }"; then
    echo "FAIL: $name's first divergence is not diagnosed as expected (\"$want\" after the dash): $one"
    failed=1
  fi
done

echo
for bin in "$build"/pipetrace-starter-*; do
  stage=${bin##*pipetrace-starter-}
  grade "$bin" "$stage"
  read -r got max < "$work/score"
  echo "starter $stage: runs, scores $got / $max"
  # It runs: its first divergence is at its own stage, not a crash or a hang before it.
  if ! grep -q "FIRST DIVERGENCE $stage: " "$work/report.txt"; then
    echo "FAIL: the $stage starter does not reach its own stage:"
    grep "FIRST DIVERGENCE" "$work/report.txt" || true
    failed=1
  fi
  if ! awk -v s="$got" -v m="$max" 'BEGIN { exit !(s <= 0.3 * m) }'; then
    echo "FAIL: the $stage starter should score low"
    failed=1
  fi
done

# The example first divergences lessons/assignments/README.md quotes must be what the grader says.
readme=$src/lessons/assignments/README.md
while IFS= read -r line; do
  grep -qxF -- "$line" "$work/firsts.txt" || { echo "FAIL: $readme quotes a first divergence the grader no longer gives: $line"; failed=1; }
done < <(awk '/<!-- mutation-test-examples -->/ { m = 1; next } m && /^```/ { if (f) exit; f = 1; next } m && f' "$readme")

elapsed=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
echo
echo "mutation test: $caught of $total mutants caught at their own stage, in $elapsed s (building them is the test grade.mutants.build)"
exit $failed
