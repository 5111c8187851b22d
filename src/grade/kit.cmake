# The student kit (issue 16): `cmake --build build --target pipetrace-kit-STAGE` writes
# build/kits/STAGE/, a folder an instructor hands to students (or makes the Classroom template
# repository): the starter, the headers the stage needs, every other stage prebuilt into one
# static library, the reference pipetrace (stripped) for gen, trace and grade, the lessons of
# that stage, the viewer, and a CMakeLists.txt that builds the student's pipetrace. Nothing a
# student's file can build on computes the student's stage:
#   - the library is every object of pipetrace except the stage's own, linked into one object
#     (ld -r) so that the helpers that do the stage's graded work (PIPETRACE_KIT_HELPERS_STAGE)
#     can be made local to it: the other stages still call them, a student's file cannot;
#   - headers that hold such a helper inline are left out (PIPETRACE_KIT_HEADERS_STAGE);
#   - the reference binary (a program to run: it is the reference) has no symbol table.
# Included by the top-level CMakeLists.txt after grade.cmake (it needs pipetrace_cli).

# Per stage: the symbols (mangled, wildcards) made local to the library, and headers left out.
# shade: E24, the reflection model (the world stage's Gouraud lighting and the pictures keep it).
set(PIPETRACE_KIT_HELPERS_shade "_ZN2pt7reflect*")
# cull: E9, Newell's normal, inline in base/newell.h (cull.cpp writes its own), left out
# with its header; local too, where a build kept a copy out of line (a debug build's weak symbol).
set(PIPETRACE_KIT_HEADERS_cull "base/newell.h")
set(PIPETRACE_KIT_HELPERS_cull "_ZN2pt13newell_normal*")
# Lessons a kit carries besides its assignment's folder and lessons/reference.
set(PIPETRACE_KIT_LESSONS_cull 01-pipeline 03-normals 04-culling)
set(PIPETRACE_KIT_LESSONS_clip 01-pipeline 05-clipping)
set(PIPETRACE_KIT_LESSONS_screen 01-pipeline 06-screen)
set(PIPETRACE_KIT_LESSONS_raster 01-pipeline 07-raster)
set(PIPETRACE_KIT_LESSONS_depth 01-pipeline 08-zbuffer)
set(PIPETRACE_KIT_LESSONS_shade 01-pipeline 09-gouraud 10-phong 11-perspective)

# A course config (lessons/assignments/README.md) whose points, partial credit and tolerances
# the kits' grade.sh and Classroom workflows score with, as the Gradescope bundle does with it;
# only that part of it goes into a kit (pipetrace config student), never its scene sets.
set(PIPETRACE_KIT_COURSE "" CACHE FILEPATH "a course config for the student kits' scoring (empty: the default points)")

find_program(PIPETRACE_OBJCOPY NAMES objcopy DOC "binutils' objcopy, which hides a kit's helpers and strips its reference binary")

function(pipetrace_kit stage)
  set(work ${CMAKE_BINARY_DIR}/kit-work/${stage})
  set(lib ${work}/libpipetrace-${stage}.a)
  set(localize)
  foreach(sym IN LISTS PIPETRACE_KIT_HELPERS_${stage})
    list(APPEND localize --localize-symbol=${sym})
  endforeach()
  # Every object pipetrace links, less the stage's own (its file is src/pipeline/STAGE.cpp) and
  # the precompiled headers, which CMake lists among a target's objects; and the image module's,
  # linked in (the student's pipetrace then loads no module).
  set(objects "$<FILTER:$<TARGET_OBJECTS:pipetrace_core>,EXCLUDE,(/src/pipeline/${stage}\\.cpp\\.o|\\.gch)$>"
              "$<$<NOT:$<BOOL:${PIPETRACE_LINK_IMAGES}>>:$<TARGET_OBJECTS:pipetrace_images_objects>>"
              "$<FILTER:$<TARGET_OBJECTS:pipetrace_grade>,EXCLUDE,\\.gch$>"
              "$<FILTER:$<TARGET_OBJECTS:pipetrace_cli>,EXCLUDE,\\.gch$>")
  add_custom_command(
    OUTPUT ${lib}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${work}
    COMMAND ${CMAKE_COMMAND} -E rm -f ${lib} ${work}/pipetrace-${stage}.o
    COMMAND ${CMAKE_LINKER} -r -o ${work}/pipetrace-${stage}.o ${objects}
    COMMAND ${PIPETRACE_OBJCOPY} --strip-debug --wildcard ${localize} ${work}/pipetrace-${stage}.o
    COMMAND ${CMAKE_AR} rcs ${lib} ${work}/pipetrace-${stage}.o
    DEPENDS ${objects}
    COMMAND_EXPAND_LISTS VERBATIM
    COMMENT "pipetrace kit: every stage but ${stage}, in one library")
  add_custom_target(pipetrace-kit-${stage}
    COMMAND ${CMAKE_COMMAND} -DSTAGE=${stage} -DSOURCE=${PROJECT_SOURCE_DIR} -DLIB=${lib} -DREFERENCE=$<TARGET_FILE:pipetrace>
            -DIMAGES=$<TARGET_FILE:pipetrace_images> -DEXPORT_TEMPLATE=${PROJECT_BINARY_DIR}/viewer-export.html
            -DOUT=${CMAKE_BINARY_DIR}/kits/${stage} -DOBJCOPY=${PIPETRACE_OBJCOPY}
            "-DHEADERS_LEFT_OUT=${PIPETRACE_KIT_HEADERS_${stage}}" "-DLESSONS=${PIPETRACE_KIT_LESSONS_${stage}}"
            -DCXX_ID=${CMAKE_CXX_COMPILER_ID} -DCXX_VERSION=${CMAKE_CXX_COMPILER_VERSION}
            -DARCH=${CMAKE_SYSTEM_PROCESSOR} -DVERSION=${PROJECT_VERSION} -DTRACING=$<BOOL:${PIPETRACE_TRACING}>
            -DCOURSE=${PIPETRACE_KIT_COURSE}
            -P ${PROJECT_SOURCE_DIR}/lessons/assignments/kit/layout.cmake
    DEPENDS ${lib} pipetrace
    VERBATIM
    COMMENT "pipetrace kit for ${stage}: build/kits/${stage}")
endfunction()

# A kit's library must link with a plain compiler: not one built with the sanitizers' runtimes.
if(PIPETRACE_OBJCOPY AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  foreach(stage IN LISTS PIPETRACE_SWAPPABLE_STAGES)
    pipetrace_kit(${stage})
  endforeach()
  add_custom_target(pipetrace-kits)
  foreach(stage IN LISTS PIPETRACE_SWAPPABLE_STAGES)
    add_dependencies(pipetrace-kits pipetrace-kit-${stage})
  endforeach()
elseif(NOT PIPETRACE_OBJCOPY)
  message(WARNING "no objcopy (binutils): the student kits (pipetrace-kit-STAGE) are not defined")
endif()
