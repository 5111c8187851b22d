include(doctest)

# Unit tests: every test_*.cpp here is one doctest suite, all linked into one runner.
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(pipetrace_tests main.cpp ${unit_sources})
target_link_libraries(pipetrace_tests PRIVATE pipetrace_core doctest::doctest)
target_compile_definitions(pipetrace_tests PRIVATE
  PIPETRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PIPETRACE_BINARY="$<TARGET_FILE:pipetrace>")
add_dependencies(pipetrace_tests pipetrace)
target_precompile_headers(pipetrace_tests PRIVATE ${PIPETRACE_PCH} <doctest/doctest.h>)
# main.cpp compiles doctest itself (DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN before its include).
set_source_files_properties(main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# The tests' own code is compiled at -O1 in a Release build: at -O3 the optimizer took half of its
# compile time, and the heavy work is in the library and the pipetrace it runs. Not lower, and not
# in the other builds: the library linked into this binary runs the copies of the templates (JSON,
# containers) that the tests compiled, and at -O0 they made the sanitizers' run of in-process
# grading twice as slow.
target_compile_options(pipetrace_tests PRIVATE $<$<CONFIG:Release>:-O1>)
# bench --scaling's llvmpipe comparator, where OSMesa was found (empty: not built).
if(TARGET pipetrace-llvmpipe)
  target_compile_definitions(pipetrace_tests PRIVATE PIPETRACE_LLVMPIPE_BINARY="$<TARGET_FILE:pipetrace-llvmpipe>")
else()
  target_compile_definitions(pipetrace_tests PRIVATE PIPETRACE_LLVMPIPE_BINARY="")
endif()
# A CTest entry that runs no doctest case fails: a ';' in a case's name splits it in CMake's
# lists, and the entry then matched nothing and passed without checking anything.
doctest_discover_tests(pipetrace_tests PROPERTIES FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")

# The house style: every C++ file as clang-format writes it with .clang-format (Debian 12's
# clang-format 14; another version may lay some lines out otherwise). Fix a file with
# `clang-format -i FILE`.
find_program(PIPETRACE_CLANG_FORMAT NAMES clang-format-14 clang-format
             DOC "clang-format, which checks the house style (.clang-format)")
file(GLOB_RECURSE pipetrace_cxx_files CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/tests/*.cpp
     ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/lessons/*.cpp ${PROJECT_SOURCE_DIR}/lessons/*.h
     ${PROJECT_SOURCE_DIR}/fuzz/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.h)
if(PIPETRACE_CLANG_FORMAT)
  add_test(NAME style.clang-format COMMAND ${PIPETRACE_CLANG_FORMAT} --dry-run --Werror ${pipetrace_cxx_files})
else()
  add_test(NAME style.clang-format COMMAND sh -c "echo 'no clang-format to check the house style: install it (tools/deps)'; exit 1")
endif()

# The trace of the default lesson scene must validate against the published JSON Schema (ajv).
find_program(NODE node REQUIRED)
set(trace_dir ${CMAKE_CURRENT_BINARY_DIR}/schema-trace)
add_test(NAME trace.default_scene.write
         COMMAND pipetrace trace ${PROJECT_SOURCE_DIR}/lessons/01-pipeline/scene.json -o ${trace_dir})
set_tests_properties(trace.default_scene.write PROPERTIES FIXTURES_SETUP schema_trace)
add_test(NAME trace.default_scene.schema
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${trace_dir})
set_tests_properties(trace.default_scene.schema PROPERTIES FIXTURES_REQUIRED schema_trace)

# The shading lessons' traces must validate too: they carry the fields of Gouraud (vertex
# normals, E24 at the vertices), Phong (normals and positions per pixel), textures (uv) and
# perspective-correct interpolation (a/w and 1/w). Each is a write fixture, then ajv.
#   09: flat and Gouraud spheres, with a window across both (the shade stage's fragments);
#       one z-buffer snapshot only, to keep it fast.
#   10: a Phong tile, with a window on it (E24 at each pixel, in every fragment).
#   11: a textured, unlit floor, perspective-correct (E26), with a window on the floor.
function(pipetrace_schema_trace name scene)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/schema-trace-${name})
  add_test(NAME trace.${name}.write
           COMMAND pipetrace trace ${PROJECT_SOURCE_DIR}/lessons/${scene} -o ${dir} ${ARGN})
  set_tests_properties(trace.${name}.write PROPERTIES FIXTURES_SETUP schema_trace_${name})
  add_test(NAME trace.${name}.schema
           COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${dir})
  set_tests_properties(trace.${name}.schema PROPERTIES FIXTURES_REQUIRED schema_trace_${name})
endfunction()
pipetrace_schema_trace(gouraud_window 09-gouraud/scene.json --window 85,55,155,60 --snapshot-every 0)
pipetrace_schema_trace(phong_window 10-phong/scene.json --window 70,60,90,64)
pipetrace_schema_trace(perspective_window 11-perspective/scene.json --interpolation perspective --window 40,80,120,84)

# Animation (lesson 12): a still trace of an animated scene is its first frame, with M(t) in
# 01-world.json; `trace --frames all` writes animation.json and a trace per frame (the folder is
# validated as a whole: animation.json, every frame's trace, and that they agree), and frames 0
# and 6 (the sail cut by the near plane) are validated again on their own, as single traces.
pipetrace_schema_trace(animation_still 12-animation/scene.json)
pipetrace_schema_trace(animation 12-animation/scene.json --frames all)
foreach(frame 0000 0006)
  add_test(NAME trace.animation.frame_${frame}.schema
           COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${CMAKE_CURRENT_BINARY_DIR}/schema-trace-animation/frame-${frame})
  set_tests_properties(trace.animation.frame_${frame}.schema PROPERTIES FIXTURES_REQUIRED schema_trace_animation)
endforeach()
# An animated camera (eye and target keys, smooth) and an animated parent and child: the eye
# stage's "animation" header and every track kind, frame by frame.
set(camera_dir ${CMAKE_CURRENT_BINARY_DIR}/schema-trace-animation_camera)
add_test(NAME trace.animation_camera.write
         COMMAND pipetrace trace ${CMAKE_CURRENT_SOURCE_DIR}/scenes/animation_camera.json -o ${camera_dir} --frames all)
set_tests_properties(trace.animation_camera.write PROPERTIES FIXTURES_SETUP schema_trace_animation_camera)
add_test(NAME trace.animation_camera.schema
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${camera_dir})
set_tests_properties(trace.animation_camera.schema PROPERTIES FIXTURES_REQUIRED schema_trace_animation_camera)
# `render --frames`: frames.json against the schema, and the PNGs and GIF it names.
set(render_dir ${CMAKE_CURRENT_BINARY_DIR}/schema-render-animation)
add_test(NAME trace.animation_render.write
         COMMAND pipetrace render ${PROJECT_SOURCE_DIR}/lessons/12-animation/scene.json -o ${render_dir} --frames 0:3)
set_tests_properties(trace.animation_render.write PROPERTIES FIXTURES_SETUP schema_render_animation)
add_test(NAME trace.animation_render.schema
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${render_dir})
set_tests_properties(trace.animation_render.schema PROPERTIES FIXTURES_REQUIRED schema_render_animation)
# A curved surface (the teapot, re-tessellated by --tessellation): the world stage's "surfaces"
# header and the override's entry in trace.json. One z-buffer snapshot, to keep it small.
set(teapot_dir ${CMAKE_CURRENT_BINARY_DIR}/schema-trace-teapot)
add_test(NAME trace.teapot.write
         COMMAND pipetrace trace ${CMAKE_CURRENT_SOURCE_DIR}/scenes/teapot.json -o ${teapot_dir} --tessellation 3 --snapshot-every 0)
set_tests_properties(trace.teapot.write PROPERTIES FIXTURES_SETUP schema_trace_teapot)
add_test(NAME trace.teapot.schema
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${teapot_dir})
set_tests_properties(trace.teapot.schema PROPERTIES FIXTURES_REQUIRED schema_trace_teapot)

# The schema's own tests: documents it must accept and mutated ones it must refuse.
add_test(NAME trace.schema.self_test
         COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/schema.test.mjs)

# The grader (issue 5). Its unit tests (test_grade.cpp) need the grade library.
target_link_libraries(pipetrace_tests PRIVATE pipetrace_grade)
# The mutation test: eleven planted bugs (tests/mutants/*.patch, applied to today's stages at
# configure time) and four starters, built as submissions (one compile and one link each: see
# src/grade/grade.cmake), then graded; and the two example bundles, each building sample
# submissions into its slot. The three build into this build folder, so they
# take turns (RESOURCE_LOCK), and the build is a test of its own so its time shows apart.
if(PIPETRACE_MUTANTS)
  add_test(NAME grade.mutants.build
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target pipetrace_mutants)
  set_tests_properties(grade.mutants.build PROPERTIES FIXTURES_SETUP grade_mutants RESOURCE_LOCK pipetrace_build_folder)
  add_test(NAME grade.mutants
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mutants/run.sh $<TARGET_FILE:pipetrace> ${CMAKE_BINARY_DIR})
  set_tests_properties(grade.mutants PROPERTIES FIXTURES_REQUIRED grade_mutants)
  foreach(bundle gradescope)
    add_test(NAME grade.bundle.${bundle}
             COMMAND ${PROJECT_SOURCE_DIR}/lessons/assignments/${bundle}/test-bundle.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    set_tests_properties(grade.bundle.${bundle} PROPERTIES RESOURCE_LOCK pipetrace_build_folder)
  endforeach()
  # The student kits (src/grade/kit.cmake): written into this build folder once, then each
  # copied away and built twice, with the reference stage and with the starter.
  if(TARGET pipetrace-kits)
    add_test(NAME grade.kits.build COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target pipetrace-kits)
    set_tests_properties(grade.kits.build PROPERTIES FIXTURES_SETUP grade_kits RESOURCE_LOCK pipetrace_build_folder)
    foreach(stage IN LISTS PIPETRACE_SWAPPABLE_STAGES)
      add_test(NAME grade.kit.${stage} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kit/test-kit.sh ${stage} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
      set_tests_properties(grade.kit.${stage} PROPERTIES FIXTURES_REQUIRED grade_kits)
    endforeach()
  endif()
endif()

# The lessons' gallery of wrong pictures (lessons/gallery): the wrong stages it needs that are
# not mutants (lessons/gallery/wrong/STAGE-what.patch, each a `diff -u` that plants one bug in
# today's src/pipeline/STAGE.cpp, applied at configure time into BUILD/gallery-wrong/STAGE-what.cpp
# by pipetrace_patched_variant, src/grade/grade.cmake), one pipetrace variant each, and the
# marker checker (tests/lessons/markers.h) that tools/gallery runs on the gallery's README with
# the wrong builds. Neither is part of `all`: tools/gallery builds them. The lessons' own test
# is test_lessons.cpp, in pipetrace_tests.
if(COMMAND pipetrace_patched_variant)
  file(GLOB _gallery_wrong CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lessons/gallery/wrong/*.patch)
  foreach(file IN LISTS _gallery_wrong)
    get_filename_component(wrong ${file} NAME_WLE)
    string(REGEX MATCH "^([a-z]+)-" _ ${wrong})
    pipetrace_patched_variant(pipetrace-gallery-${wrong} "${CMAKE_MATCH_1}" ${file} ${CMAKE_BINARY_DIR}/gallery-wrong _defined)
    if(_defined)
      set_target_properties(pipetrace-gallery-${wrong} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    endif()
  endforeach()
endif()
add_executable(pipetrace_lesson_check EXCLUDE_FROM_ALL lessons/lesson_check.cpp)
target_link_libraries(pipetrace_lesson_check PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(pipetrace_lesson_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
