// The output folder of render and trace: pipetrace replaces only what it wrote itself.
#pragma once
#include <string>

namespace pt {

// Makes `dir` ready to be written: created if new; if it exists it must hold nothing but
// pipetrace's own files (an earlier render or trace, looked at all the way down), which are
// then removed. Anything else, and the folder is left untouched and an InputError says why.
void prepare_output(const std::string& dir);

}  // namespace pt
