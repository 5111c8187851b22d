include(doctest)

# Unit tests: every test_*.cpp here is one doctest suite, all linked into one runner.
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(pipetrace_tests main.cpp ${unit_sources})
target_link_libraries(pipetrace_tests PRIVATE pipetrace_core doctest::doctest)
target_compile_definitions(pipetrace_tests PRIVATE
  PIPETRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PIPETRACE_BINARY="$<TARGET_FILE:pipetrace>")
add_dependencies(pipetrace_tests pipetrace)
doctest_discover_tests(pipetrace_tests)

# The trace of the default lesson scene must validate against the published JSON Schema (ajv).
find_program(NODE node REQUIRED)
set(trace_dir ${CMAKE_CURRENT_BINARY_DIR}/schema-trace)
add_test(NAME trace.default_scene.write
         COMMAND pipetrace trace ${PROJECT_SOURCE_DIR}/lessons/01-pipeline/scene.json -o ${trace_dir})
set_tests_properties(trace.default_scene.write PROPERTIES FIXTURES_SETUP schema_trace)
add_test(NAME trace.default_scene.schema
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/web/tests/validate-trace.mjs ${trace_dir})
set_tests_properties(trace.default_scene.schema PROPERTIES FIXTURES_REQUIRED schema_trace)
# The schema's own tests: documents it must accept and mutated ones it must refuse.
add_test(NAME trace.schema.self_test
         COMMAND ${NODE} --test ${PROJECT_SOURCE_DIR}/web/tests/schema.test.mjs)
