#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder's image (choose the Ubuntu
# 24.04 base image in the assignment's settings: pipetrace needs CMake 3.25 and nlohmann-json
# 3.11). It installs what pipetrace needs, then builds the reference pipetrace (the grader,
# pipetrace-reference) and a pipetrace whose stage is a slot that run_autograder compiles each
# submission into: the rest of pipetrace is compiled here, once, so a submission costs one
# compile and one link.
#
# The bundle (zip this folder's files with a copy of pipetrace beside them as pipetrace/):
#   setup.sh, run_autograder, STAGE (the assignment's stage: cull, clip, screen, raster, depth or
#   shade), hidden-seed (the first seed of the hidden scenes: keep it out of the students' sight).
#
# Every path can be changed through the environment, so a test can run the bundle elsewhere:
#   PIPETRACE_STAGE       the stage (default: the file STAGE beside this script)
#   PIPETRACE_SOURCE      the pipetrace source tree (default: pipetrace/ beside this script, which
#                         Gradescope unpacks in /autograder/source/)
#   PIPETRACE_BUILD       the build folder (default: /autograder/build)
#   PIPETRACE_TARGET      the target a submission is built as (default: pipetrace)
#   PIPETRACE_SLOT        the file a submission is copied to (default: $PIPETRACE_BUILD/student/STAGE.cpp)
#   PIPETRACE_SKIP_DEPS=1    install nothing
#   PIPETRACE_CONFIGURED=1   the build folder is configured already, with its slot: build only
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
stage=${PIPETRACE_STAGE:-$(cat "$here/STAGE")}
src=${PIPETRACE_SOURCE:-$here/pipetrace}
build=${PIPETRACE_BUILD:-/autograder/build}
target=${PIPETRACE_TARGET:-pipetrace}
slot=${PIPETRACE_SLOT:-$build/student/$stage.cpp}

if [ "${PIPETRACE_SKIP_DEPS:-0}" != 1 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # nodejs: pipetrace's CMake project looks for it (its trace-schema tests), though the grader never runs it.
  apt-get install -y -qq --no-install-recommends cmake g++ make pkg-config libglm-dev nlohmann-json3-dev \
    libopenimageio-dev doctest-dev libcli11-dev libtinyobjloader-dev libcpp-httplib-dev nodejs
fi

# The slot starts as the assignment's starter: the build folder configures and builds from day one.
mkdir -p "$(dirname "$slot")"
cp "$src/lessons/assignments/$stage/starter.cpp" "$slot"
targets=("$target")
if [ "${PIPETRACE_CONFIGURED:-0}" != 1 ]; then
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPIPETRACE_MUTANTS=OFF \
    -DPIPETRACE_STUDENT_STAGE="$stage" -DPIPETRACE_STUDENT_FILE="$slot" >/dev/null
  targets+=(pipetrace-reference)
fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
echo "setup: $stage assignment ready in $build"
