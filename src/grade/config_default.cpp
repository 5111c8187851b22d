// The grader's default course config: what it grades with when no --config is given, parsed
// exactly as a file is (grade/config.cpp), and what `pipetrace config default` writes out.
#include "grade/config.h"

namespace pt::grade {

// The points are out of 10 per assignment; lessons/assignments/<stage>/README.md states the same
// (tests/test_grade.cpp checks that they agree).
const char* default_config_text() {
  return R"json(// pipetrace's course config: the grading that `pipetrace grade` uses when no --config is given.
// Copy it, change it, and grade with `pipetrace grade --config FILE --assignment STAGE ...`.
// Every key is explained in lessons/assignments/README.md ("The course config"); comments are allowed.
{
  "pipetrace_course": 1,
  "assignments": {
    "cull": {
      "parts": {
        "cull.normal": {"points": 4, "partial_credit": "fraction"},
        "cull.verdict": {"points": 6, "partial_credit": "fraction"}
      },
      // No scene sets of its own: the scenes come from the command line (--scenes, --hidden-scenes).
      "visible": {"generate": [], "files": []},
      "hidden": {"generate": [], "files": [], "visibility": "visible"},
      // Only tolerances that differ from the defaults: "geometry", "depth", "colour", "png".
      "tolerances": {},
      // A part no scene exercises gets its points, and says so (a course of its own should "refuse").
      "unexercised": "full_marks"
    },
    "clip": {
      "parts": {
        "clip.project": {"points": 1, "partial_credit": "fraction"},
        "clip.trivial": {"points": 1, "partial_credit": "fraction"},
        "clip.crossings": {"points": 4, "partial_credit": "fraction"},
        "clip.attributes": {"points": 1, "partial_credit": "fraction"},
        "clip.output": {"points": 3, "partial_credit": "fraction"}
      },
      "visible": {"generate": [], "files": []},
      "hidden": {"generate": [], "files": [], "visibility": "visible"},
      "tolerances": {},
      "unexercised": "full_marks"
    },
    "screen": {
      "parts": {
        "screen.divide": {"points": 4, "partial_credit": "fraction"},
        "screen.viewport": {"points": 5, "partial_credit": "fraction"},
        "screen.attributes": {"points": 1, "partial_credit": "fraction"}
      },
      "visible": {"generate": [], "files": []},
      "hidden": {"generate": [], "files": [], "visibility": "visible"},
      "tolerances": {},
      "unexercised": "full_marks"
    },
    "raster": {
      "parts": {
        "raster.coverage": {"points": 6, "partial_credit": "fraction"},
        "raster.edges": {"points": 2, "partial_credit": "fraction"},
        "raster.depth": {"points": 1, "partial_credit": "fraction"},
        "raster.attributes": {"points": 1, "partial_credit": "fraction"}
      },
      "visible": {"generate": [], "files": []},
      "hidden": {"generate": [], "files": [], "visibility": "visible"},
      "tolerances": {},
      "unexercised": "full_marks"
    },
    "depth": {
      "parts": {
        "depth.z": {"points": 3, "partial_credit": "fraction"},
        "depth.test": {"points": 5, "partial_credit": "fraction"},
        "depth.buffer": {"points": 2, "partial_credit": "fraction"}
      },
      "visible": {"generate": [], "files": []},
      "hidden": {"generate": [], "files": [], "visibility": "visible"},
      "tolerances": {},
      "unexercised": "full_marks"
    },
    "shade": {
      "parts": {
        "shade.terms": {"points": 4, "partial_credit": "fraction"},
        "shade.values": {"points": 3, "partial_credit": "fraction"},
        "shade.colour": {"points": 3, "partial_credit": "fraction"}
      },
      "visible": {"generate": [], "files": []},
      "hidden": {"generate": [], "files": [], "visibility": "visible"},
      "tolerances": {},
      "unexercised": "full_marks"
    }
  }
}
)json";
}

}  // namespace pt::grade
