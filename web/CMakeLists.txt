# The web viewer's tests (Node, Playwright driving Debian's chromium), registered with CTest.
find_program(NODE node REQUIRED)

# pipetrace export's template: the viewer bundled by esbuild into one HTML file (web/export/).
# pipetrace looks for it beside itself; it is made again when a viewer file changes.
file(GLOB_RECURSE viewer_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/app/*
     ${PROJECT_SOURCE_DIR}/web/export/*)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/viewer-export.html
  COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/export/build.mjs ${PROJECT_BINARY_DIR}/viewer-export.html
  DEPENDS ${viewer_files} ${PROJECT_SOURCE_DIR}/web/package-lock.json
  COMMENT "Bundling the viewer into one HTML file (viewer-export.html, for pipetrace export)")
add_custom_target(viewer_export ALL DEPENDS ${PROJECT_BINARY_DIR}/viewer-export.html)
add_dependencies(pipetrace viewer_export)

# web.viewer: a real trace served by `pipetrace view`, clicked through in chromium
# (web/tests/viewer.test.mjs). Screenshots are kept in the build folder.
set(viewer_artefacts ${CMAKE_CURRENT_BINARY_DIR}/viewer-artefacts)
add_test(NAME web.viewer COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/viewer.test.mjs)
set_tests_properties(web.viewer PROPERTIES
  ENVIRONMENT "PIPETRACE_BIN=$<TARGET_FILE:pipetrace>;PIPETRACE_ARTEFACTS=${viewer_artefacts}"
  TIMEOUT 120)

# web.viewer.frames: an animation (lesson 12, trace --frames all) served by `pipetrace view`, its
# frames stepped in chromium (web/tests/viewer-frames.test.mjs). Same screenshots folder.
add_test(NAME web.viewer.frames COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/viewer-frames.test.mjs)
set_tests_properties(web.viewer.frames PROPERTIES
  ENVIRONMENT "PIPETRACE_BIN=$<TARGET_FILE:pipetrace>;PIPETRACE_ARTEFACTS=${viewer_artefacts}"
  TIMEOUT 120)

# web.viewer.accuracy: the hand-written accuracy study in web/tests/fixtures/accuracy/ (the folder
# bench --accuracy writes) served by `pipetrace view`, its plot, table and selection checked in
# chromium (web/tests/accuracy.test.mjs). Same screenshots folder.
add_test(NAME web.viewer.accuracy COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/accuracy.test.mjs)
set_tests_properties(web.viewer.accuracy PROPERTIES
  ENVIRONMENT "PIPETRACE_BIN=$<TARGET_FILE:pipetrace>;PIPETRACE_ARTEFACTS=${viewer_artefacts}"
  TIMEOUT 120)

# web.export: the file pipetrace export writes, opened from file:// in chromium with no server
# and stepped through all eight stages (web/tests/export.test.mjs). Same screenshots folder.
add_test(NAME web.export COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/export.test.mjs)
set_tests_properties(web.export PROPERTIES
  ENVIRONMENT "PIPETRACE_BIN=$<TARGET_FILE:pipetrace>;PIPETRACE_ARTEFACTS=${viewer_artefacts}"
  TIMEOUT 120)

# web.compare: two traces of lesson 01 (flat, Gouraud) served by `pipetrace view A B` and compared
# in chromium (web/tests/compare.test.mjs). Same screenshots folder.
add_test(NAME web.compare COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/compare.test.mjs)
set_tests_properties(web.compare PROPERTIES
  ENVIRONMENT "PIPETRACE_BIN=$<TARGET_FILE:pipetrace>;PIPETRACE_ARTEFACTS=${viewer_artefacts}"
  TIMEOUT 120)

# web.server: `pipetrace view`'s server without a browser: the Host check, idle connections
# timed out while others are served, --port 0 (web/tests/server.test.mjs).
add_test(NAME web.server COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/server.test.mjs)
set_tests_properties(web.server PROPERTIES ENVIRONMENT "PIPETRACE_BIN=$<TARGET_FILE:pipetrace>" TIMEOUT 120)

# web.engines: every npm package in the lock file accepts Debian 12's Node and the Node in use
# (web/engines.mjs, which tools/deps also runs).
add_test(NAME web.engines COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/engines.test.mjs)
# web.devcontainer: .devcontainer/ is Debian 12 and runs tools/deps and tools/build.
add_test(NAME web.devcontainer COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/devcontainer.test.mjs)

# web.lint: ESLint (web/eslint.config.js) on the viewer and the web tests.
add_test(NAME web.lint
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/node_modules/eslint/bin/eslint.js --max-warnings 0 app export tests engines.mjs eslint.config.js
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)

# The viewer's checks on a real `bench --accuracy` folder (lesson 13's scene, one run per
# setting): every field the page reads, the Pareto flags, the images it names.
set(accuracy_dir ${CMAKE_CURRENT_BINARY_DIR}/accuracy-lesson13)
add_test(NAME web.accuracy.lesson13.write
         COMMAND pipetrace bench --accuracy ${PROJECT_SOURCE_DIR}/lessons/13-accuracy/scene.json -o ${accuracy_dir} --runs 1)
set_tests_properties(web.accuracy.lesson13.write PROPERTIES FIXTURES_SETUP accuracy_lesson13)
add_test(NAME web.accuracy.lesson13.check COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/check-accuracy.mjs ${accuracy_dir})
set_tests_properties(web.accuracy.lesson13.check PROPERTIES FIXTURES_REQUIRED accuracy_lesson13)
