// The JSON every record, plan and scene is written in: nlohmann's, keys in insertion order.
#pragma once
#include <nlohmann/json.hpp>

#include "base/vec.h"

namespace pt {

using ojson = nlohmann::ordered_json;

// Matrices and vectors for the trace: matrices row by row, as the lecture writes them.
ojson rows(const dmat4& m);
ojson rows(const dmat3& m);
ojson arr(const dvec3& v);
ojson arr(const dvec4& v);

}  // namespace pt
