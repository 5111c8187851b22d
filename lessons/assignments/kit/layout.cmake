# Lays out a student kit (src/grade/kit.cmake runs this with cmake -P). Inputs: STAGE, SOURCE
# (pipetrace's tree), LIB (every stage but STAGE, one library), REFERENCE (pipetrace), IMAGES (its image module), OUT, OBJCOPY,
# HEADERS_LEFT_OUT, LESSONS, CXX_ID, CXX_VERSION, ARCH, VERSION, TRACING, COURSE (a course config, or "").
cmake_minimum_required(VERSION 3.25)
set(kit ${SOURCE}/lessons/assignments/kit)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/include ${OUT}/lib ${OUT}/bin ${OUT}/lessons/assignments/${STAGE})

# The headers the stage needs: what the reference stage and the starter include, and what
# those include, less the headers that hold the stage's graded work.
function(quoted_includes file out)
  file(STRINGS ${file} lines REGEX "^#include \"")
  set(found)
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" h "${line}")
    list(APPEND found ${h})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
quoted_includes(${SOURCE}/src/pipeline/${STAGE}.cpp todo)
quoted_includes(${SOURCE}/lessons/assignments/${STAGE}/starter.cpp more)
list(APPEND todo ${more})
set(done)
while(todo)
  list(POP_FRONT todo h)
  if(h IN_LIST done)
    continue()
  endif()
  if(h IN_LIST HEADERS_LEFT_OUT)
    message(FATAL_ERROR "the ${STAGE} stage or its starter includes ${h}, which its kit leaves out (src/grade/kit.cmake)")
  endif()
  list(APPEND done ${h})
  get_filename_component(dir ${h} DIRECTORY)
  file(COPY ${SOURCE}/src/${h} DESTINATION ${OUT}/include/${dir})
  quoted_includes(${SOURCE}/src/${h} more)
  list(APPEND todo ${more})
endwhile()

file(COPY ${LIB} DESTINATION ${OUT}/lib)
file(COPY_FILE ${REFERENCE} ${OUT}/bin/pipetrace-reference)
file(COPY_FILE ${IMAGES} ${OUT}/bin/libpipetrace_images.so)  # the reference loads it from beside itself
execute_process(COMMAND ${OBJCOPY} --strip-all ${OUT}/bin/pipetrace-reference RESULT_VARIABLE stripped)
if(NOT stripped EQUAL 0)
  message(FATAL_ERROR "objcopy --strip-all ${OUT}/bin/pipetrace-reference failed")
endif()

# The student's file (their copy of the starter, where they work), and the assignment.
file(COPY_FILE ${SOURCE}/lessons/assignments/${STAGE}/starter.cpp ${OUT}/${STAGE}.cpp)
file(COPY ${SOURCE}/lessons/assignments/${STAGE}/README.md ${SOURCE}/lessons/assignments/${STAGE}/starter.cpp
     DESTINATION ${OUT}/lessons/assignments/${STAGE})
file(COPY ${SOURCE}/lessons/reference DESTINATION ${OUT}/lessons)
foreach(lesson IN LISTS LESSONS)
  file(COPY ${SOURCE}/lessons/${lesson} DESTINATION ${OUT}/lessons)
endforeach()

# The viewer (pipetrace view finds kit/web beside the folder its executable is in).
file(COPY ${SOURCE}/web/app DESTINATION ${OUT}/web)
# pipetrace export's template (the viewer in one HTML file), which it finds in kit/web.
file(COPY ${EXPORT_TEMPLATE} DESTINATION ${OUT}/web)
if(EXISTS ${SOURCE}/web/node_modules/katex/dist)
  file(COPY ${SOURCE}/web/node_modules/katex/dist DESTINATION ${OUT}/web/node_modules/katex)
else()
  message(WARNING "web/node_modules/katex is not installed (tools/deps): the kit's viewer will show equations as TeX")
endif()

# What the library was built for: the kit's CMakeLists.txt checks it.
set(OS "unknown system")
if(EXISTS /etc/os-release)
  file(STRINGS /etc/os-release pretty REGEX "^PRETTY_NAME=")
  string(REGEX REPLACE "^PRETTY_NAME=\"?([^\"]*)\"?$" "\\1" OS "${pretty}")
endif()
string(REGEX MATCH "^[0-9]+" CXX_MAJOR "${CXX_VERSION}")
configure_file(${kit}/PLATFORM.in ${OUT}/PLATFORM @ONLY)
configure_file(${kit}/CMakeLists.txt.in ${OUT}/CMakeLists.txt @ONLY)
configure_file(${kit}/README.md.in ${OUT}/README.md @ONLY)
file(COPY ${kit}/grade.sh DESTINATION ${OUT} FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# The course's scoring of this assignment, if it has its own (its scene sets stay out).
set(config)
if(COURSE)
  execute_process(COMMAND ${OUT}/bin/pipetrace-reference config student ${COURSE} --assignment ${STAGE} -o ${OUT}/course.json
                  RESULT_VARIABLE written ERROR_VARIABLE said)
  if(NOT written EQUAL 0)
    message(FATAL_ERROR "PIPETRACE_KIT_COURSE=${COURSE}: ${said}")
  endif()
  set(config --config ${OUT}/course.json)
endif()

# GitHub Classroom: one test per part of the rubric, with its points, read off the reference.
execute_process(COMMAND ${OUT}/bin/pipetrace-reference grade --build-log ${kit}/README.md.in --stage ${STAGE} ${config} --format json
                OUTPUT_VARIABLE report RESULT_VARIABLE graded)
string(JSON parts LENGTH "${report}" tests)
set(STEPS "")
set(REPORTER_ENV "")
set(runners)
math(EXPR last "${parts} - 1")
foreach(i RANGE ${last})
  string(JSON check GET "${report}" tests ${i} check)
  string(JSON name GET "${report}" tests ${i} name)
  string(JSON points GET "${report}" tests ${i} max_score)
  string(REGEX REPLACE "\\.0+$" "" points "${points}")
  string(REPLACE "\"" "'" name "${name}")
  string(REGEX REPLACE "^[a-z]+\\." "" id "${check}")
  string(TOUPPER "${id}" ID)
  list(APPEND runners ${id})
  string(APPEND REPORTER_ENV "          ${ID}_RESULTS: \"\${{steps.${id}.outputs.result}}\"\n")
  string(APPEND STEPS "      - name: ${check}\n"
                      "        id: ${id}\n"
                      "        uses: classroom-resources/autograding-command-grader@v1\n"
                      "        with:\n"
                      "          test-name: \"${name}\"\n"
                      "          command: ./grade.sh part ${check}\n"
                      "          timeout: 1\n"
                      "          max-score: ${points}\n")
endforeach()
list(JOIN runners "," RUNNERS)
configure_file(${kit}/classroom.yml.in ${OUT}/.github/workflows/classroom.yml @ONLY)
message(STATUS "pipetrace kit for ${STAGE}: ${OUT}")
