// The stages' recorders: each turns what its stage witnessed (pipeline/witness.h), with the
// stage's inputs and output, into the stage's trace records. The stages compute; these write.
#pragma once
#include "pipeline/types.h"
#include "pipeline/witness.h"
#include "plan/plan.h"
#include "trace/recorder.h"

namespace pt {

// 03-cull.json: each polygon's Np . V (E9) and verdict.
void record_cull(const WorldOut& world, const CullWitness& witness, StageLog& log);
// 04-clip.json: E10's inputs and outputs and E11's values for each polygon shown, E12's
// verdict, and E13 plane by plane with each crossing.
void record_clip(const Plan& plan, const WorldOut& world, const EyeOut& eye, const ClipWitness& witness, StageLog& log);

}  // namespace pt
