# libFuzzer targets (clang only): configure with CXX=clang++ -DPIPETRACE_FUZZ=ON, or run tools/fuzz.
#   fuzz_scene     bytes -> parse_scene: anything but InputError escaping, or a crash, is a bug
#   fuzz_pipeline  bytes -> a generated scene -> make_plan + run_pipeline: no crash, no NaN, depth in [0, 1]
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PIPETRACE_FUZZ needs clang for libFuzzer (CXX=clang++); "
                      "Debian: apt-get install clang libclang-rt-14-dev")
endif()

set(PIPETRACE_FUZZ_SANITIZERS "address,undefined" CACHE STRING "sanitizers the fuzz targets and the library run with")
set(fuzz_san -fsanitize=${PIPETRACE_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# The library is instrumented for coverage (fuzzer-no-link) and the sanitizers. Everything that
# links it in this build tree gets the sanitizer runtime too, so pipetrace and pipetrace_tests
# still link here (they are not built by tools/fuzz, which builds only the fuzz targets).
target_compile_options(pipetrace_core PRIVATE -fsanitize=fuzzer-no-link ${fuzz_san})
target_link_options(pipetrace_core INTERFACE -fsanitize=${PIPETRACE_FUZZ_SANITIZERS})

foreach(name fuzz_scene fuzz_pipeline)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pipetrace_core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_san} -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${PIPETRACE_FUZZ_SANITIZERS})
endforeach()
