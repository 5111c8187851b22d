#include "scene/animation.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "scene/load.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// The segment [keys[i], keys[i+1]] holding t and the fraction u along it; i = -1 before the
// first key, i = n - 1 after the last (then u is 0 and the end key is held).
template <class Key>
std::pair<int, double> segment(const std::vector<Key>& keys, double t) {
  if (t <= keys.front().t) return {-1, 0.0};
  if (t >= keys.back().t) return {int(keys.size()) - 1, 0.0};
  int i = 0;
  while (keys[i + 1].t <= t) ++i;
  return {i, (t - keys[i].t) / (keys[i + 1].t - keys[i].t)};
}

template <class Key>
void describe(const std::vector<Key>& keys, int i, double u, ojson* track) {
  if (!track) return;
  if (i < 0)
    *track = {{"held", "before the first key"}, {"key", 0}};
  else if (i == int(keys.size()) - 1)
    *track = {{"held", "after the last key"}, {"key", i}};
  else
    *track = {{"keys", {i, i + 1}}, {"t", {keys[i].t, keys[i + 1].t}}, {"u", u}};
}

double ease(double u) { return u * u * (3 - 2 * u); }  // smoothstep: 0 and 1 with zero slope

}  // namespace

dvec3 vec_at(const std::vector<VecKey>& keys, Easing e, double t, ojson* track) {
  auto [i, u] = segment(keys, t);
  describe(keys, i, u, track);
  dvec3 v;
  if (i < 0)
    v = keys.front().value;
  else if (i == int(keys.size()) - 1)
    v = keys.back().value;
  else if (e == Easing::Linear)
    v = keys[i].value + u * (keys[i + 1].value - keys[i].value);
  else {
    // Catmull-Rom: through p1 and p2, with tangents from the neighbours (the ends repeated).
    const dvec3 &p1 = keys[i].value, &p2 = keys[i + 1].value;
    const dvec3 &p0 = i > 0 ? keys[i - 1].value : p1,
                &p3 = i + 2 < int(keys.size()) ? keys[i + 2].value : p2;
    v = 0.5 * (2.0 * p1 + (p2 - p0) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * (u * u) +
               (3.0 * p1 - p0 - 3.0 * p2 + p3) * (u * u * u));
  }
  if (track) (*track)["value"] = arr(v);
  return v;
}

dmat4 rotation_at(const std::vector<RotKey>& keys, Easing e, double t, ojson* track) {
  auto q = [](const RotKey& k) { return glm::angleAxis(glm::radians(k.degrees), k.axis); };
  auto [i, u] = segment(keys, t);
  describe(keys, i, u, track);
  glm::dquat r;
  if (i < 0)
    r = q(keys.front());
  else if (i == int(keys.size()) - 1)
    r = q(keys.back());
  // GLM takes the short way
  else
    r = glm::slerp(q(keys[i]), q(keys[i + 1]), e == Easing::Linear ? u : ease(u));
  if (track) (*track)["quaternion"] = {r.w, r.x, r.y, r.z}, (*track)["eased"] = e == Easing::Smooth;
  return glm::mat4_cast(r);
}

AnimationState animate(const Animation& a, int frame, double t) {
  AnimationState s;
  s.frame = frame, s.t = t;
  dmat4 T(1.0), R(1.0), S(1.0);
  ojson track;
  if (!a.translate.empty())
    T = translation(vec_at(a.translate, a.easing, t, &track)), s.tracks["translate"] = track;
  if (!a.rotate.empty()) R = rotation_at(a.rotate, a.easing, t, &track), s.tracks["rotate"] = track;
  if (!a.scale.empty())
    S = scaling(vec_at(a.scale, a.easing, t, &track)), s.tracks["scale"] = track;
  s.matrix = T * R * S;
  return s;
}

Scene scene_at_frame(const Scene& scene, int frame) {
  Scene s = scene;
  const double t = frame / scene.fps;
  const std::string where =
      scene.file + ": at frame " + std::to_string(frame) + " (t = " + std::to_string(t) + " s): ";
  for (Object& o : s.objects) {
    if (o.animation.empty()) continue;
    o.state = animate(o.animation, frame, t);
    o.local = o.state->matrix * o.still;
  }
  CameraAnimation& ca = s.camera.animation;
  if (!ca.empty()) {
    AnimationState cs;
    cs.frame = frame, cs.t = t;
    ojson track;
    if (!ca.eye.empty())
      s.camera.eye = vec_at(ca.eye, ca.easing, t, &track), cs.tracks["eye"] = track;
    if (!ca.target.empty())
      s.camera.target = vec_at(ca.target, ca.easing, t, &track), cs.tracks["target"] = track;
    s.camera.state = cs;
    const dvec3 n = s.camera.target - s.camera.eye;
    if (!(glm::length(n) >= 1e-12))
      throw InputError(
          where + "camera.animate: the eye reaches the target; the view direction is undefined");
    if (glm::length(glm::cross(s.camera.up, glm::normalize(n))) < 1e-9)
      throw InputError(
          where +
          "camera.animate: the view direction becomes parallel to up; choose another up or other keys");
  }
  try {
    check_world_finite(s);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (at frame " + std::to_string(frame) +
                     ", t = " + std::to_string(t) + " s)");
  }
  return s;
}

}  // namespace pt
