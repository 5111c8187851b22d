cmake_minimum_required(VERSION 3.25)
project(pipetrace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# A multiply and an add are rounded apart, as the lecture's equations are written, whatever the
# processor: GCC fuses them into one FMA by default wherever the target has it (C++20 or not),
# which changes values in the last bit (src/base/wide_vectors.h).
add_compile_options(-ffp-contract=off)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(doctest REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's OpenImageIO CMake config names /usr/include/opencv4, which exists only with
# OpenCV installed; its pkg-config file does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# cpp-httplib ships only pkg-config; `pipetrace view` serves the viewer with it.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(pipetrace_core STATIC
  # Bottom to top, as the README's layers: each folder includes only folders listed above it.
  src/base/json.cpp
  src/base/stage.cpp
  src/base/matrices.cpp
  src/base/boundaries.cpp
  src/base/parallel.cpp
  src/frame/image_module.cpp
  src/frame/image_io.cpp
  src/frame/resolve.cpp
  src/frame/covered.cpp
  src/scene/scene.cpp
  src/scene/transforms.cpp
  src/scene/json_reader.cpp
  src/scene/load.cpp
  src/scene/obj.cpp
  src/scene/animation.cpp
  src/scene/sphere.cpp
  src/scene/bench_sphere.cpp
  src/scene/bezier.cpp
  src/scene/surfaces.cpp
  src/scene/teapot.cpp
  src/scene/knobs.cpp
  src/plan/attributes.cpp
  src/plan/plan.cpp
  src/trace/recorder.cpp
  src/pipeline/reflection.cpp
  src/pipeline/texture.cpp
  src/pipeline/world.cpp
  src/pipeline/eye.cpp
  src/pipeline/cull.cpp
  src/pipeline/clip.cpp
  src/pipeline/screen.cpp
  src/pipeline/raster.cpp
  src/pipeline/depth.cpp
  src/pipeline/shade.cpp
  src/records/world.cpp
  src/records/eye.cpp
  src/records/reflection.cpp
  src/records/cull.cpp
  src/records/clip.cpp
  src/records/screen.cpp
  src/records/raster.cpp
  src/records/depth.cpp
  src/records/shade.cpp
  src/run/pipeline.cpp
  src/report/eye_pictures.cpp
  src/report/screen_pictures.cpp
  src/report/pixel_pictures.cpp
  src/report/shade_pictures.cpp
  src/report/pictures.cpp
  src/report/trace_folder.cpp
  src/bench/spread.cpp
  src/bench/timing.cpp
  src/bench/memory.cpp
  src/robust/hard_cases.cpp
  src/accuracy/reference.cpp
  src/accuracy/metrics.cpp
  src/accuracy/bench.cpp
  src/accuracy/plot.cpp
)
target_include_directories(pipetrace_core PUBLIC src)
# OFF only to measure what being traceable costs an untraced run (tools/bench-tracing-overhead).
option(PIPETRACE_TRACING "compile the tracer's calls in (OFF: pipetrace cannot trace)" ON)
target_compile_definitions(pipetrace_core PUBLIC PIPETRACE_TRACING=$<BOOL:${PIPETRACE_TRACING}>)
target_compile_options(pipetrace_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(pipetrace_core PUBLIC glm::glm nlohmann_json::nlohmann_json
                      tinyobjloader::tinyobjloader_double Threads::Threads ${CMAKE_DL_LIBS})

# OpenImageIO, in a module of its own that a run loads only when it reads or writes an image
# (frame/image_module.h says why). A student kit links its object in instead.
add_library(pipetrace_images_objects OBJECT src/frame/oiio_module.cpp)
set_target_properties(pipetrace_images_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pipetrace_images_objects PRIVATE src)
target_compile_options(pipetrace_images_objects PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(pipetrace_images_objects PRIVATE PkgConfig::OIIO)
add_library(pipetrace_images MODULE $<TARGET_OBJECTS:pipetrace_images_objects>)
set_target_properties(pipetrace_images PROPERTIES PREFIX lib OUTPUT_NAME pipetrace_images)
target_link_libraries(pipetrace_images PRIVATE PkgConfig::OIIO)
target_compile_definitions(pipetrace_core PRIVATE PIPETRACE_IMAGE_MODULE="$<TARGET_FILE:pipetrace_images>")
add_dependencies(pipetrace_core pipetrace_images)
# tools/sanitize links it in instead: gcc 12's LeakSanitizer crashes at exit ("Tracer caught
# signal 11") scanning the thread-local storage of libraries loaded with dlopen.
option(PIPETRACE_LINK_IMAGES "link the image module into every program rather than load it on first use" OFF)
if(PIPETRACE_LINK_IMAGES)
  add_library(pipetrace_images_linked STATIC $<TARGET_OBJECTS:pipetrace_images_objects>)
  target_link_libraries(pipetrace_images_linked PUBLIC PkgConfig::OIIO)
  target_link_libraries(pipetrace_core PUBLIC pipetrace_images_linked)
  target_compile_definitions(pipetrace_core PRIVATE PIPETRACE_IMAGES_LINKED=1)
endif()

add_executable(pipetrace src/cli/main.cpp src/cli/bench.cpp src/cli/diff.cpp src/cli/explain.cpp src/cli/explain_polygon.cpp src/cli/depth_replay.cpp src/cli/export.cpp src/cli/trace_files.cpp src/cli/view.cpp src/cli/frames.cpp src/cli/output.cpp src/cli/batch.cpp
               src/cli/llvmpipe.cpp)
target_link_libraries(pipetrace PRIVATE pipetrace_core CLI11::CLI11 PkgConfig::HTTPLIB)
target_compile_definitions(pipetrace PRIVATE PIPETRACE_WEB_DIR="${PROJECT_SOURCE_DIR}/web"
                           PIPETRACE_EXPORT_TEMPLATE="${PROJECT_BINARY_DIR}/viewer-export.html")
target_compile_options(pipetrace PRIVATE -Wall -Wextra)

# bench --scaling's comparator (issue 17): the same scene drawn by Mesa's llvmpipe through
# OSMesa (Debian: libosmesa6-dev, in tools/deps). Without it, bench says llvmpipe was not measured.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  add_executable(pipetrace-llvmpipe src/llvmpipe/main.cpp src/llvmpipe/options.cpp src/llvmpipe/context.cpp
                 src/llvmpipe/camera.cpp src/llvmpipe/lighting.cpp src/llvmpipe/draw.cpp)
  target_link_libraries(pipetrace-llvmpipe PRIVATE pipetrace_core PkgConfig::OSMESA)
  # libOSMesa exports every GL call itself, the buffer-object ones too: no loader needed.
  target_compile_definitions(pipetrace-llvmpipe PRIVATE GL_GLEXT_PROTOTYPES)
  target_compile_options(pipetrace-llvmpipe PRIVATE -Wall -Wextra)
  add_dependencies(pipetrace pipetrace-llvmpipe)  # bench --scaling runs it from pipetrace's folder
else()
  message(STATUS "OSMesa not found: pipetrace-llvmpipe is not built, bench --scaling will not measure llvmpipe "
                 "(install libosmesa6-dev and reconfigure)")
endif()

# The grader (issue 5), and pipetrace with a student's stage swapped in (PIPETRACE_STUDENT_STAGE).
include(src/grade/grade.cmake)
# The student kits (issue 16): every stage but one, prebuilt, with that stage's starter.
include(src/grade/kit.cmake)

# Compile time: most files include the JSON library (through base/json.h), GLM and the same
# standard headers, and parsing them was most of each file's compile. Each target parses them
# once, into a precompiled header.
set(PIPETRACE_PCH <nlohmann/json.hpp> <glm/glm.hpp> <algorithm> <cmath> <filesystem> <fstream>
    <functional> <map> <optional> <set> <sstream> <string> <vector>)
foreach(target pipetrace_core pipetrace_grade pipetrace_cli)
  target_precompile_headers(${target} PRIVATE ${PIPETRACE_PCH})
endforeach()

enable_testing()
add_subdirectory(tests)
add_subdirectory(web)

# libFuzzer targets (clang only); tools/fuzz configures build-fuzz with this on.
option(PIPETRACE_FUZZ "build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(PIPETRACE_FUZZ)
  add_subdirectory(fuzz)
endif()
