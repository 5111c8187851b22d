// pipetrace-llvmpipe's command line: which bench --scaling row to draw, and how many times.
#pragma once
#include <stdexcept>

namespace pt::llvmpipe {

struct Options {
  int frequency = 0;  // the icosphere's (20 f^2 triangles)
  bool cull = true;   // the object's backface culling (E9), GL_CULL_FACE here
  int size = 0;       // square image, pixels
  int runs = 0;       // timed draws, after one untimed warm-up draw
};

// A bad command line: the message says what was wrong and how to write it; exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --frequency F --cull on|off --size N --runs R, each required once; UsageError if not.
Options parse_options(int argc, const char* const* argv);

}  // namespace pt::llvmpipe
