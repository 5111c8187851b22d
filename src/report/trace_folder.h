// The report side of a run, above the pipeline: the trace folder a traced run leaves (every
// stage's JSON, the frame, the pictures if asked, and trace.json last).
#pragma once
#include <string>

#include "run/pipeline.h"

namespace pt {

// The manifest's fixed facts: the conventions every number in the trace follows.
ojson conventions(const Scene& scene);

// Writes the frame (colour.png, depth.exr, depth.png) into dir; returns their names.
ojson write_frame(const Frame& frame, const std::string& dir);

// Writes a whole trace folder: every stage's JSON, the frame, and trace.json last. With
// `pictures`, each traced stage's state is first drawn as PNG files in its folder and named in
// its JSON header (report/pictures.h); without, nothing of them is computed.
void write_trace(const Scene& scene, const Plan& plan, const RunResult& result, Recorder& recorder,
                 bool pictures = false);

}  // namespace pt
