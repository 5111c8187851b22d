#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder's image (choose the Ubuntu
# 24.04 base image in the assignment's settings: pipetrace needs CMake 3.25 and nlohmann-json
# 3.11). It installs what pipetrace needs, builds the reference pipetrace (the grader) and the
# student kit of the assignment's stage (lessons/assignments/kit), and configures the kit's
# build with the starter as the student's file: run_autograder builds each submission exactly as
# a student builds it from the kit (the same headers, the same library, where the stage's
# helpers cannot be called), one compile and one link.
#
# The bundle (zip this folder's files with a copy of pipetrace beside them as pipetrace/):
#   setup.sh, run_autograder, unprivileged, STAGE (the assignment's stage: cull, clip, screen, raster, depth or
#   shade), hidden-seed (the first seed of the hidden scenes: keep it out of the students' sight),
#   or instead of hidden-seed a course config course.json (its parts, points and scene sets;
#   lessons/assignments/README.md), which is checked here.
#
# Every path can be changed through the environment, so a test can run the bundle elsewhere:
#   PIPETRACE_STAGE       the stage (default: the file STAGE beside this script)
#   PIPETRACE_SOURCE      the pipetrace source tree (default: pipetrace/ beside this script, which
#                         Gradescope unpacks in /autograder/source/)
#   PIPETRACE_BUILD       pipetrace's build folder (default: /autograder/build); the kit is
#                         written to its kits/STAGE/
#   PIPETRACE_SUBMISSION_BUILD  the kit's build folder, where submissions are built
#                         (default: /autograder/submission-build); the submission is copied to
#                         its student/STAGE.cpp
#   PIPETRACE_KIT         where the kit is copied for the submissions' builds (default: /autograder/kit)
#   PIPETRACE_PRIVATE     the grader's own folder, root's alone (default: /autograder/private)
#   PIPETRACE_SHARED_BUILD=1 leave pipetrace's build and source folders open (a test's, shared
#                         with other tests); by default both become root's alone
#   PIPETRACE_SKIP_DEPS=1    install nothing
#   PIPETRACE_CONFIGURED=1   pipetrace's build folder is configured already: build only
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
stage=${PIPETRACE_STAGE:-$(cat "$here/STAGE")}
src=${PIPETRACE_SOURCE:-$here/pipetrace}
build=${PIPETRACE_BUILD:-/autograder/build}
subbuild=${PIPETRACE_SUBMISSION_BUILD:-/autograder/submission-build}
kit=${PIPETRACE_KIT:-/autograder/kit}
private=${PIPETRACE_PRIVATE:-/autograder/private}

if [ "${PIPETRACE_SKIP_DEPS:-0}" != 1 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # nodejs: pipetrace's CMake project looks for it (its trace-schema tests), though the grader never
  # runs it; patch: CMake plants the gallery's bugs with it when it configures (else it warns).
  apt-get install -y -qq --no-install-recommends cmake g++ make pkg-config libglm-dev nlohmann-json3-dev \
    libopenimageio-dev doctest-dev libcli11-dev libtinyobjloader-dev libcpp-httplib-dev nodejs patch
fi

if [ "${PIPETRACE_CONFIGURED:-0}" != 1 ]; then
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPIPETRACE_MUTANTS=OFF >/dev/null
fi
cmake --build "$build" -j"$(nproc)" --target pipetrace "pipetrace-kit-$stage"
# A course config is checked here, when the instructor uploads the bundle, not on the first
# submission: a mistake in it, or a scene set that leaves a part unexercised, stops the build.
if [ -f "$here/course.json" ]; then
  "$build/pipetrace" config check "$here/course.json" --assignment "$stage"
fi
# What a submission may reach, run as nobody (its build and its traces): the kit without its
# reference binary, and the folder it is built in. What it may not: the grader (a build that
# ran it would hand in the reference's trace), pipetrace's build and source, the bundle.
rm -rf "$private" "$kit" "$subbuild"
mkdir -p "$private" && chmod 0700 "$private"
cp "$build/pipetrace" "$build/libpipetrace_images.so" "$private/"  # the image module, loaded from beside pipetrace
cp -r "$build/kits/$stage" "$kit" && rm -rf "$kit/bin" && chmod -R a+rX "$kit"
chmod 0700 "$here"
[ "${PIPETRACE_SHARED_BUILD:-0}" = 1 ] || chmod 0700 "$build" "$src"
# The submission's file starts as the starter: the kit's build configures and builds from day one.
mkdir -p "$subbuild/student"
cp "$src/lessons/assignments/$stage/starter.cpp" "$subbuild/student/$stage.cpp"
[ "$(id -u)" -ne 0 ] || chown -R nobody "$subbuild"
"$here/unprivileged" cmake -S "$kit" -B "$subbuild" -DSTUDENT_FILE="$subbuild/student/$stage.cpp" >/dev/null
"$here/unprivileged" cmake --build "$subbuild" -j"$(nproc)"
echo "setup: $stage assignment ready: the grader $private/pipetrace, submissions built as nobody in $subbuild"
