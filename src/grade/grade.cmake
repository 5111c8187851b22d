# Issue 5: the grader, and pipetrace builds with one stage swapped for someone else's file (a
# student's, or a planted bug's). Included by the top-level CMakeLists.txt once pipetrace_core
# and pipetrace are defined.
#
# How a stage is swapped without recompiling the rest: the swapped file is compiled alone (an
# object library), and linked before libpipetrace_core.a; the linker takes the stage's functions
# from it and never pulls the reference stage's object out of the archive (a file that leaves
# out one of the stage's functions gets a "multiple definition" error naming it). The command
# line's sources are compiled once, into the object library pipetrace_cli, which pipetrace and
# every variant link. So a variant costs one compile and one link.

add_library(pipetrace_grade STATIC
  src/grade/folder.cpp
  src/grade/compare.cpp
  src/grade/comparer.cpp
  src/grade/compare_cull.cpp
  src/grade/compare_clip.cpp
  src/grade/compare_screen.cpp
  src/grade/compare_raster.cpp
  src/grade/compare_depth.cpp
  src/grade/compare_shade.cpp
  src/grade/diagnose.cpp
  src/grade/report.cpp
  src/grade/reap.cpp
  src/grade/sandbox.cpp
  src/grade/bounded.cpp
  src/grade/run.cpp
  src/grade/gen.cpp
  src/grade/config.cpp
  src/grade/config_default.cpp
  src/grade/coverage.cpp
  src/grade/cli.cpp
)
target_link_libraries(pipetrace_grade PUBLIC pipetrace_core PRIVATE CLI11::CLI11)
target_compile_options(pipetrace_grade PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(pipetrace PRIVATE pipetrace_grade)

set(PIPETRACE_SWAPPABLE_STAGES cull clip screen raster depth shade)
# What pipetrace links, before any student stage is added: a variant links the same.
get_target_property(_pipetrace_cli_libraries pipetrace LINK_LIBRARIES)
# pipetrace's own sources, compiled once with its definitions and options, for it and the variants.
get_target_property(_pipetrace_cli_sources pipetrace SOURCES)
add_library(pipetrace_cli OBJECT ${_pipetrace_cli_sources})
target_link_libraries(pipetrace_cli PRIVATE ${_pipetrace_cli_libraries})
target_compile_definitions(pipetrace_cli PRIVATE $<TARGET_PROPERTY:pipetrace,COMPILE_DEFINITIONS>)
target_compile_options(pipetrace_cli PRIVATE $<TARGET_PROPERTY:pipetrace,COMPILE_OPTIONS>)
set_property(TARGET pipetrace PROPERTY SOURCES $<TARGET_OBJECTS:pipetrace_cli>)

# pipetrace_variant(NAME STAGE FILE): the executable NAME, pipetrace with src/pipeline/STAGE.cpp
# replaced by FILE; not part of `all`.
function(pipetrace_variant name stage file)
  if(NOT stage IN_LIST PIPETRACE_SWAPPABLE_STAGES)
    message(FATAL_ERROR "pipetrace_variant: ${stage} is not a stage that can be swapped (${PIPETRACE_SWAPPABLE_STAGES})")
  endif()
  add_library(${name}-stage OBJECT EXCLUDE_FROM_ALL ${file})
  target_link_libraries(${name}-stage PRIVATE pipetrace_core)
  # A stage function whose signature differs from stages.h would be a new overload, and the
  # reference stage would be linked in its place without a word: make that an error.
  target_compile_options(${name}-stage PRIVATE -Wall -Wextra -Werror=missing-declarations)
  add_executable(${name} EXCLUDE_FROM_ALL $<TARGET_OBJECTS:pipetrace_cli>)
  target_link_libraries(${name} PRIVATE ${name}-stage ${_pipetrace_cli_libraries})
endfunction()

# A planted bug is a patch, not a copy of the stage: PATCH is a `diff -u` against today's
# src/pipeline/STAGE.cpp (a description, then the diff), applied here at configure time.
# pipetrace_patched_variant(NAME STAGE PATCH DIR DEFINED): writes DIR/<PATCH's name>.cpp, the
# stage with the patch applied (rewritten only when its text changed, so an unchanged variant
# is not compiled again), and defines the variant NAME on it (pipetrace_variant); DEFINED is set
# to TRUE. Editing the patch or the stage configures again. A patch that no longer applies (the
# stage changed under it) stops nothing: a warning says how to re-make it, NAME is left
# undefined, DEFINED is FALSE, and a binary NAME left from an earlier build is removed, so
# whatever runs it (tests/mutants/run.sh) fails naming it instead of running a stale one.
find_program(PIPETRACE_PATCH patch DOC "GNU patch, which plants the mutants' and the gallery's bugs (tests/mutants/*.patch)")
function(pipetrace_patched_variant name stage patch dir defined)
  get_filename_component(variant ${patch} NAME_WLE)
  file(RELATIVE_PATH shown ${PROJECT_SOURCE_DIR} ${patch})
  set(source ${PROJECT_SOURCE_DIR}/src/pipeline/${stage}.cpp)
  set(out ${dir}/${variant}.cpp)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${patch} ${source})
  set(${defined} FALSE PARENT_SCOPE)
  if(NOT PIPETRACE_PATCH)
    message(WARNING "${shown}: no `patch` program (GNU patch) to apply it, so ${name} is not defined; install it (tools/deps)")
  elseif(NOT EXISTS ${source})
    message(WARNING "${shown}: src/pipeline/${stage}.cpp does not exist, so ${name} is not defined")
  else()
    file(MAKE_DIRECTORY ${dir})
    execute_process(
      COMMAND ${PIPETRACE_PATCH} --force --fuzz=0 --no-backup-if-mismatch --reject-file=- -o ${out}.new ${source} ${patch}
      WORKING_DIRECTORY ${dir} RESULT_VARIABLE result OUTPUT_VARIABLE said ERROR_VARIABLE said)
    if(result EQUAL 0)
      file(COPY_FILE ${out}.new ${out} ONLY_IF_DIFFERENT)
      file(REMOVE ${out}.new)
      pipetrace_variant(${name} ${stage} ${out})
      set(${defined} TRUE PARENT_SCOPE)
      return()
    endif()
    string(STRIP "${said}" said)
    message(WARNING "${shown} no longer applies to src/pipeline/${stage}.cpp (the stage changed under it), so ${name} "
                    "is not defined. Re-make it: plant the bug in today's src/pipeline/${stage}.cpp and `diff -u` it "
                    "(the patch's header says what the bug is). patch said:\n${said}")
  endif()
  file(REMOVE ${out}.new ${out} ${CMAKE_BINARY_DIR}/${name})
endfunction()

# A student's stage: -DPIPETRACE_STUDENT_STAGE=clip -DPIPETRACE_STUDENT_FILE=/path/clip.cpp makes
# build/pipetrace run the student's clip stage, and build/pipetrace-reference the reference's
# (the grader: `pipetrace-reference grade --scenes ... --submission-binary build/pipetrace`).
set(PIPETRACE_STUDENT_STAGE "" CACHE STRING "the stage a student implements: cull, clip, screen, raster, depth or shade (empty: none)")
set(PIPETRACE_STUDENT_FILE "" CACHE FILEPATH "the student's file for PIPETRACE_STUDENT_STAGE (the same functions as src/pipeline/<stage>.cpp)")
if(PIPETRACE_STUDENT_STAGE)
  if(NOT PIPETRACE_STUDENT_STAGE IN_LIST PIPETRACE_SWAPPABLE_STAGES)
    message(FATAL_ERROR "PIPETRACE_STUDENT_STAGE=${PIPETRACE_STUDENT_STAGE}: not a stage a student implements; choose one of ${PIPETRACE_SWAPPABLE_STAGES}")
  endif()
  if(NOT EXISTS "${PIPETRACE_STUDENT_FILE}")
    message(FATAL_ERROR "PIPETRACE_STUDENT_FILE=${PIPETRACE_STUDENT_FILE}: no such file; give the path of your ${PIPETRACE_STUDENT_STAGE}.cpp "
                        "(start from lessons/assignments/${PIPETRACE_STUDENT_STAGE}/starter.cpp)")
  endif()
  message(STATUS "pipetrace: the ${PIPETRACE_STUDENT_STAGE} stage is ${PIPETRACE_STUDENT_FILE}; the reference is pipetrace-reference")
  add_library(pipetrace_student_stage OBJECT ${PIPETRACE_STUDENT_FILE})
  target_link_libraries(pipetrace_student_stage PRIVATE pipetrace_core)
  target_compile_options(pipetrace_student_stage PRIVATE -Wall -Wextra -Werror=missing-declarations)
  add_executable(pipetrace-reference $<TARGET_OBJECTS:pipetrace_cli>)
  target_link_libraries(pipetrace-reference PRIVATE ${_pipetrace_cli_libraries})
  target_link_libraries(pipetrace PRIVATE pipetrace_student_stage)
endif()

# The mutation test's planted bugs (tests/mutants/NN-STAGE-what.patch, applied to today's
# stages into BUILD/mutants/NN-STAGE-what.cpp), one variant each, and four of the starters.
# Built by the tests (the target pipetrace_mutants), not by `all`.
# Off by default under the sanitizers (tools/sanitize): there the mutation test and the bundles
# take ten minutes and exercise no grader code that tests/test_grade.cpp does not.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(_pipetrace_mutants_default OFF)
else()
  set(_pipetrace_mutants_default ON)
endif()
option(PIPETRACE_MUTANTS "define the mutation test's variants (tests/mutants) and the bundles' slots, and their tests" ${_pipetrace_mutants_default})
if(PIPETRACE_MUTANTS)
  file(GLOB _pipetrace_mutants CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/mutants/[0-9][0-9]-*.patch)
  set(_pipetrace_mutant_targets)
  foreach(file IN LISTS _pipetrace_mutants)
    get_filename_component(mutant ${file} NAME_WLE)
    string(REGEX MATCH "^[0-9][0-9]-([a-z]+)-" _ ${mutant})
    pipetrace_patched_variant(pipetrace-mutant-${mutant} "${CMAKE_MATCH_1}" ${file} ${CMAKE_BINARY_DIR}/mutants _defined)
    if(_defined)
      list(APPEND _pipetrace_mutant_targets pipetrace-mutant-${mutant})
    endif()
  endforeach()
  # Four of the starters, built into the tree as the mutants are: each must build, run and score
  # low (the kits' tests, tests/kit, build all six from their kits).
  foreach(stage cull screen depth shade)
    pipetrace_variant(pipetrace-starter-${stage} ${stage} ${PROJECT_SOURCE_DIR}/lessons/assignments/${stage}/starter.cpp)
    list(APPEND _pipetrace_mutant_targets pipetrace-starter-${stage})
  endforeach()
  add_custom_target(pipetrace_mutants DEPENDS ${_pipetrace_mutant_targets})
endif()
