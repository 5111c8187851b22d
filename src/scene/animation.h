// Keyframed animation (E5): an animated object's model -> world transform changes frame by
// frame, M_local(t) = M_anim(t) * (Mn ... M1), with M_anim(t) = T(t) R(t) S(t) from its keys.
#pragma once
#include "scene/scene.h"

namespace pt {

// Where `keys` are at time t: linear or Catmull-Rom between the two keys around t, held at the
// first and last key outside them. `track` gets the keys used, u and the value, for the trace.
dvec3 vec_at(const std::vector<VecKey>& keys, Easing e, double t, ojson* track);
// Rotations as unit quaternions (GLM), slerp'd the short way between the two keys around t.
dmat4 rotation_at(const std::vector<RotKey>& keys, Easing e, double t, ojson* track);

AnimationState animate(const Animation& a, int frame, double t);

// The scene as it is at frame f (time f / fps): each animated object's M_local and the camera's
// eye and target set for that time, and checked as the loader checks a scene, naming the frame.
Scene scene_at_frame(const Scene& scene, int frame);

}  // namespace pt
