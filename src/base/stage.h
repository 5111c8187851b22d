// The lecture's eight steps, by name: what the plan runs, the recorder traces and the grader
// compares.
#pragma once
#include <optional>
#include <string>

namespace pt {

enum class Stage : int { World, Eye, Cull, Clip, Screen, Raster, Depth, Shade };
constexpr int kStageCount = 8;
const char* stage_name(Stage s);
std::optional<Stage> stage_from_name(const std::string& name);

// Tracing can be compiled out (cmake -DPIPETRACE_TRACING=OFF), only to measure what an untraced
// run pays for being traceable: each stage starts with `if constexpr (!kTracing) log = nullptr;`,
// so the compiler drops every traced branch (tools/bench-tracing-overhead compares the two).
#ifndef PIPETRACE_TRACING
#define PIPETRACE_TRACING 1
#endif
inline constexpr bool kTracing = PIPETRACE_TRACING;

}  // namespace pt
