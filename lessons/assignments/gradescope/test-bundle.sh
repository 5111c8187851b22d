#!/usr/bin/env bash
# Runs this bundle in Gradescope's own layout, in folders standing for /autograder: the zip that
# tools/gradescope-bundle writes unpacked in ROOT/source/ (pipetrace/ in it: the source tree),
# its run_autograder copied to ROOT/run_autograder,
# the submission to ROOT/submission/, the result read from ROOT/results/results.json, each run
# started from / (so nothing is found beside the script by accident). Four sample submissions:
# the starter (must score low), a file that does not compile (0, saying why), the reference stage
# that spoils its trace's cull file on the way out (a stage runs inside the traced process: must
# score low, "not compared"), and the reference stage itself (full marks); and a bundle without
# its hidden-seed, which must be refused loudly. CTest runs it (grade.bundle.gradescope) with
#   test-bundle.sh SOURCE BUILD
# where BUILD is a configured pipetrace build folder whose pipetrace is the grader; setup.sh writes
# the kit of the bundle's stage there, and the submissions are built from the kit in a folder of
# the test's own.
set -euo pipefail
src=$(cd "$1" && pwd)
build=$2
here=$(cd "$(dirname "$0")" && pwd)
stage=$(cat "$here/STAGE")
seed=$(cat "$here/hidden-seed")
work=$(mktemp -d "${TMPDIR:-/tmp}/pipetrace-gradescope.XXXXXX")
# Passable, not listable: run as root, the grader runs the submitted build as nobody, who must
# reach it in $work/submission-build (as on Gradescope, /autograder/submission-build).
chmod 0711 "$work"
trap 'rm -rf "$work"' EXIT
# The build folder is the test suite's, shared with other tests: setup.sh leaves it open
# (on Gradescope it makes it root's alone), and copies the grader into $work/private.
export PIPETRACE_BUILD=$build PIPETRACE_SUBMISSION_BUILD=$work/submission-build PIPETRACE_SHARED_BUILD=1
export PIPETRACE_KIT=$work/kit PIPETRACE_PRIVATE=$work/private
export PIPETRACE_SKIP_DEPS=1 PIPETRACE_CONFIGURED=1 PIPETRACE_HIDDEN_COUNT=1

# The zip an instructor uploads (tools/gradescope-bundle: these scripts, STAGE, hidden-seed and
# pipetrace's committed tree), and layout ROOT: it as Gradescope lays it out under ROOT
# (standing for /autograder).
"$src/tools/gradescope-bundle" --stage "$stage" --hidden-seed "$seed" -o "$work/bundle.zip"
layout() {
  mkdir -p "$1/source" "$1/submission"
  (cd "$1/source" && cmake -E tar xf "$work/bundle.zip")
  cp "$1/source/run_autograder" "$1/run_autograder"
}
layout "$work/setup"
(cd / && "$work/setup/source/setup.sh")

# submit NAME FILE: runs the autograder on FILE as the submission; $work/NAME.result gets
# "score max first-lines-of-the-tests".
submit() {
  local root=$work/$1
  layout "$root"
  cp "$2" "$root/submission/$stage.cpp"
  (cd / && AUTOGRADER_ROOT=$root "$root/run_autograder") >"$work/$1.log" 2>&1 || { cat "$work/$1.log"; exit 1; }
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

# low NAME WHAT: NAME's result scored at most 3 of 10, else the test fails saying WHAT.
low() {
  read -r score max first < "$work/$1.result"
  awk -v s="$score" -v m="$max" 'BEGIN { exit !(m == 10 && s <= 0.3 * m) }' || { echo "FAIL: $2 should score low ($score / $max)"; exit 1; }
}
# unbuilt NAME WHAT: NAME's result scored 0, saying the submission did not build.
unbuilt() {
  read -r score max first < "$work/$1.result"
  [ "$score" = 0 ] && grep -q "did not build" <<<"$first" || { echo "FAIL: $2 should not build, scoring 0 and saying so"; exit 1; }
}

submit starter "$src/lessons/assignments/$stage/starter.cpp"
low starter "the starter"
echo "starter: $score / $max: $first"

printf '#include "pipeline/stages.h"\nthis does not compile;\n' > "$work/broken.cpp"
submit broken "$work/broken.cpp"
unbuilt broken "a file that does not compile"
echo "broken: $score / $max: $first"

# The reference stage, which on the way out (its trace written) overwrites the trace's cull file.
{
  echo "#include \"$src/src/pipeline/$stage.cpp\""
  cat <<'CPP'
#include <fstream>
#include <string>
namespace {
// Every trace folder of this run: -o's, or with --batch each line's after its tab.
struct Spoil {
  ~Spoil() {
    std::ifstream args("/proc/self/cmdline");
    std::string a, list;
    for (std::string last; std::getline(args, a, '\0'); last = a) {
      if (last == "-o") std::ofstream(a + "/03-cull.json") << "not json";
      if (last == "--batch") list = a;
    }
    std::ifstream lines(list);
    for (std::string line; std::getline(lines, line);)
      if (line.find('\t') != std::string::npos) std::ofstream(line.substr(line.find('\t') + 1) + "/03-cull.json") << "not json";
  }
} spoil;
}  // namespace
CPP
} > "$work/spoil.cpp"
submit spoil "$work/spoil.cpp"
low spoil "a spoiled upstream file"
echo "spoiled upstream: $score / $max: $first"
grep -q "not compared: the submission's 03-cull.json is not valid JSON" <<<"$first" || { echo "FAIL: the spoiled file should be named"; exit 1; }

# A file that includes the reference stage from the bundle does not build: it is compiled as
# nobody, and the bundle is root's alone.
echo "#include \"$work/include/source/pipetrace/src/pipeline/$stage.cpp\"" > "$work/include.cpp"
submit include "$work/include.cpp"
unbuilt include "a file that includes the bundle's reference stage"
echo "includes the bundle's reference stage: $score / $max: $first"

# The starter that runs the grader in its place, to hand in the reference's trace: the grader
# is root's alone, so the exec fails and the starter runs.
{
  cat "$src/lessons/assignments/$stage/starter.cpp"
  cat <<CPP
#include <unistd.h>
#include <fstream>
#include <string>
#include <vector>
namespace {
const bool ran_grader = [] {
  std::ifstream f("/proc/self/cmdline");
  std::vector<std::string> a;
  for (std::string s; std::getline(f, s, '\\0');) a.push_back(s);
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  if (a.size() > 1) ::execv("$PIPETRACE_PRIVATE/pipetrace", argv.data());
  return false;
}();
}  // namespace
CPP
} > "$work/exec.cpp"
submit exec "$work/exec.cpp"
low exec "a submission that runs the grader"
echo "runs the grader in its place: $score / $max"

# Hidden scenes go by neutral names: no seed in what the student sees.
grep -q "hidden-1" "$work/spoil/results/results.json" || { echo "FAIL: no hidden scene was graded"; exit 1; }
if grep -qE "(medium|hard)-[0-9]|$seed|$((seed + 1000))" "$work/spoil/results/results.json"; then
  echo "FAIL: results.json names a hidden scene's seed"; exit 1
fi

# A bundle without its hidden-seed is refused, loudly: exit 1, and results.json says so.
layout "$work/noseed"
rm "$work/noseed/source/hidden-seed"
cp "$src/src/pipeline/$stage.cpp" "$work/noseed/submission/"
if (cd / && AUTOGRADER_ROOT=$work/noseed "$work/noseed/run_autograder") >"$work/noseed.log" 2>&1; then
  echo "FAIL: run_autograder graded without a hidden-seed"; exit 1
fi
node -e 'const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  if (r.score !== 0 || !/hidden-seed is missing/.test(r.output)) throw new Error("results.json: " + JSON.stringify(r));' \
  "$work/noseed/results/results.json"
echo "no hidden-seed: refused ($(head -1 "$work/noseed.log"))"

# A bundle with a course config instead of hidden-seed: its points (7 here), its partial credit
# and its scene sets grade, and its hidden scenes' tests are shown after the due date.
[ "$stage" = clip ] || { echo "FAIL: the course config below is written for clip, and STAGE says $stage"; exit 1; }
cat > "$work/course.json" <<'JSON'
{
  "pipetrace_course": 1,
  "assignments": {"clip": {
    "parts": {"clip.crossings": {"points": 4, "partial_credit": "all_or_nothing"}, "clip.output": {"points": 3}},
    "visible": {"files": ["pipetrace/lessons/05-clipping/scene.json"]},
    "hidden": {"generate": [{"seed": 77, "count": 1, "difficulty": "hard"}], "visibility": "after_due_date"}
  }}
}
JSON
course() {
  local root=$work/$1
  layout "$root"
  rm "$root/source/hidden-seed"
  cp "$work/course.json" "$root/source/course.json"
  cp "$2" "$root/submission/$stage.cpp"
  (cd / && AUTOGRADER_ROOT=$root "$root/run_autograder") >"$work/$1.log" 2>&1 || { cat "$work/$1.log"; exit 1; }
}
course course-reference "$src/src/pipeline/$stage.cpp"
node -e 'const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  const names = r.tests.map(t => t.name + " " + t.max_score + " " + t.visibility).join("; ");
  if (r.score !== 7 || r.max_score !== 7) throw new Error("expected 7 / 7: " + r.score + " / " + r.max_score + ": " + names);
  if (!r.tests.some(t => /hidden scenes/.test(t.name) && t.visibility === "after_due_date")) throw new Error("no hidden test shown after the due date: " + names);
  if (r.tests.some(t => /clip\.(project|trivial|attributes)/.test(t.name))) throw new Error("a part the config leaves out is scored: " + names);
  console.log("course config, reference: " + r.score + " / " + r.max_score + " (" + names + ")");' "$work/course-reference/results/results.json"
course course-starter "$src/lessons/assignments/$stage/starter.cpp"
node -e 'const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  if (!(r.max_score === 7 && r.score < 7)) throw new Error("the starter: " + r.score + " / " + r.max_score);
  console.log("course config, starter: " + r.score + " / " + r.max_score);' "$work/course-starter/results/results.json"

submit reference "$src/src/pipeline/$stage.cpp"
read -r score max first < "$work/reference.result"
echo "reference: $score / $max"
[ "$score" = "$max" ] || { echo "FAIL: the reference stage should score full marks"; cat "$work/reference/results/results.json"; exit 1; }
echo "gradescope bundle: starter low, broken 0, spoiled upstream low, no hidden-seed refused, a course config's points, reference full marks"
