// `pipetrace render|trace --frames A:B`: an animated scene drawn frame by frame.
#pragma once
#include <string>

#include "plan/plan.h"
#include "scene/scene.h"
#include "trace/recorder.h"

namespace pt {

struct FrameRange {
  int first = 0, last = 0;
};
// "A:B" (frames A to B, both included) or "all" (the scene's animation.frames).
FrameRange parse_frames(const std::string& text, const Scene& scene, int most);

// render: DIR/frame-NNNN.png for each frame, DIR/animation.gif, DIR/frames.json.
// trace: a full trace per frame in DIR/frame-NNNN/, listed by DIR/animation.json. The planner
// decides afresh for every frame.
void render_frames(const Scene& scene, const PlanOptions& options, FrameRange range,
                   const std::string& dir);
void trace_frames(const Scene& scene, const PlanOptions& options, FrameRange range,
                  const std::string& dir, const TraceFilter& filter, bool pictures);

}  // namespace pt
