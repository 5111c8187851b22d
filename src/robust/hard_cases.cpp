#include "robust/hard_cases.h"

#include <stdexcept>

namespace pt {

std::vector<std::string> hard_case_ids() { return {}; }

HardCaseResult run_hard_case(const std::string& id, Arithmetic) {
  throw std::invalid_argument("unknown hard case \"" + id + "\"");
}

std::vector<DepthPrecisionRow> depth_precision_table() { return {}; }

}  // namespace pt
