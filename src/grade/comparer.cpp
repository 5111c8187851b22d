// The Comparer's shared loop and bookkeeping: the stages in order, the checks' results, reading
// both traces' files, and the manifests compared first (trace.json).
#include "grade/comparer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "base/boundaries.h"
#include "grade/diagnose.h"

namespace pt::grade {

void Comparer::run() {
  if (!manifests()) return;
  cull();
  clip();
  screen();
  mark_pixels_of_bad_polygons();
  raster();
  mark_pixels_of_bad_polygons();
  depth();
  shade();
}

CheckResult& Comparer::check(const char* id) {
  for (CheckResult& c : res_.checks)
    if (c.id == id) return c;
  throw std::logic_error(std::string("no check ") + id);
}

void Comparer::fail(const char* id, const std::string& message) {
  CheckResult& c = check(id);
  if (c.failed++ == 0) c.message = message;
  if (res_.first.empty()) res_.first = message;
}

void Comparer::ok(const char* id, size_t n) { check(id).compared += n; }

// The later parts of a stage that a polygon (or fragment) never reached, because an earlier
// part diverged there: they fail too, since their inputs did not agree.
void Comparer::unreached(std::initializer_list<const char*> ids, const std::string& at) {
  for (const char* id : ids) {
    CheckResult& c = check(id);
    if (c.failed++ == 0)
      c.message = at + ": not compared, since an earlier part of this stage already diverged there";
  }
}

bool Comparer::bad(int64_t p) const { return bad_.count(p) > 0; }

bool Comparer::bad_px(int i, int j) const { return bad_px_[size_t(j) * W_ + i] != 0; }

void Comparer::set_bad_px(int i, int j) { bad_px_[size_t(j) * W_ + i] = 1; }

// What a diagnosis (diagnose.h) reads at a divergence: the field, both values, their records.
Divergence Comparer::divergence(const char* check, const Diff& d, const Json* r, const Json* s) {
  Divergence v;
  v.check = check, v.path = d.path, v.expected = d.expected, v.got = d.got, v.ref = r, v.sub = s;
  return v;
}

void Comparer::all_checks_of(Stage s, const std::function<void(CheckResult&)>& f) {
  for (CheckResult& c : res_.checks)
    if (find_check(c.id)->stage == s) f(c);
}

const Json* Comparer::ref_file(const std::string& name) {
  std::string err;
  const Json* j = ref_.json(name, err);
  if (!j) throw std::runtime_error("the reference trace: " + err);
  return j;
}

bool Comparer::traced(const Json* manifest, Stage s) {
  for (const Json& e : array_or_empty(field(manifest, "stages")))
    if (as_str(field(&e, "stage")) == stage_name(s)) {
      const Json* t = field(&e, "traced");  // a stage the plan reduced has its records too
      return t && t->is_boolean() && t->get<bool>();
    }
  return false;
}

// The records of stage s from both traces, or false with the stage's checks settled.
bool Comparer::load(Stage s, const Json*& r, const Json*& sb) {
  if (!broken_.empty()) {
    all_checks_of(s, [&](CheckResult& c) { c.message = "not compared: " + broken_; });
    return false;
  }
  if (!traced(rman_, s)) {
    all_checks_of(s, [&](CheckResult& c) {
      c.message = std::string("not compared: the reference trace does not trace the ") +
                  stage_name(s) + " stage";
    });
    return false;
  }
  const std::string name = stage_file(s);
  r = field(ref_file(name), "records");
  if (!r || !r->is_array())
    throw std::runtime_error("the reference trace: " + name + " has no records");
  std::string why;
  if (!traced(sman_, s))
    why = "the submission's trace does not include the " + std::string(stage_name(s)) +
          " stage (trace.json)";
  const Json* file = why.empty() ? sub_.json(name, why) : nullptr;
  if (why.empty()) {
    sb = field(file, "records");
    if (!sb || !sb->is_array())
      why = sub_.where(name) + " has no \"records\" list";
    else if (as_str(field(file, "stage")) != stage_name(s))
      why = sub_.where(name) + " is not the " + std::string(stage_name(s)) + " stage's file";
  }
  if (!why.empty()) {
    all_checks_of(
        s, [&](CheckResult& c) { fail(c.id.c_str(), std::string(stage_name(s)) + ": " + why); });
    broken_ = why;
    return false;
  }
  return true;
}

// Another stage's records, for the evidence of what a stage passed on; nullptr if unreadable.
const Json* Comparer::records(const TraceFolder& f, const Json* manifest, Stage s) {
  if (!traced(manifest, s)) return nullptr;
  std::string err;
  const Json* r = field(f.json(stage_file(s), err), "records");
  return r && r->is_array() ? r : nullptr;
}

bool Comparer::final_images(const std::string& name, const char* check, const char* stage, Image& a,
                            Image& b) {
  if (ref_.size(name) < 0) return false;
  const std::string ea = read_image(ref_, name, scratch_, 0, 16 * W_ * H_, a);
  if (!ea.empty()) throw std::runtime_error("the reference trace: " + ea);
  const std::string eb = read_image(sub_, name, scratch_, a.width, a.height, b);
  if (!eb.empty()) {
    fail(check, std::string(stage) + ": " + eb);
    return false;
  }
  // a resolved image of several samples per pixel: not the grid the stages drew
  return a.width == W_ && a.height == H_;
}

Comparer::PassedOn Comparer::passed_on(Stage s) {
  const Json* r = records(ref_, rman_, s);
  const Json* sb = records(sub_, sman_, s);
  return {r ? by_polygon(*r) : Index{}, sb ? by_polygon(*sb) : Index{}, r && sb};
}

const Json* Comparer::header(const TraceFolder& f, Stage s, const char* key) {
  std::string err;
  return field(f.json(stage_file(s), err), key);
}

void Comparer::each_polygon(Stage stage, const Json& R, const Index& sub, const char* missing,
                            bool skip_bad, const Visit& visit,
                            const std::function<void(int64_t p, const Json& r)>& on_missing) {
  for (const Json& r : R) {
    const auto p = as_int(field(&r, "polygon"));
    if (!p || (skip_bad && bad(*p))) continue;
    const std::string at = std::string(stage_name(stage)) + ": polygon " + std::to_string(*p);
    auto it = sub.find(*p);
    if (it != sub.end()) {
      visit(*p, r, *it->second, at);
      continue;
    }
    fail(missing, at + ": no record in " + stage_file(stage));
    if (on_missing) on_missing(*p, r);
  }
}

bool Comparer::manifests() {
  rman_ = ref_file("trace.json");
  std::string why = sub_.check();
  if (why.empty()) {
    sman_ = sub_.json("trace.json", why);
    if (sman_ && as_int(field(sman_, "pipetrace_trace")) != 1)
      why = sub_.where("trace.json") + " is not a pipetrace trace (version 1)";
  }
  const Json* img = field(rman_, "image");
  auto w = as_int(field(img, "width")), h = as_int(field(img, "height"));
  if (!w || !h || *w < 1 || *h < 1 || *w > 65536 || *h > 65536)
    throw std::runtime_error("the reference trace.json has no image size");
  W_ = int(*w), H_ = int(*h);
  bad_px_.assign(size_t(W_) * H_, 0);
  if (why.empty())
    for (const char* key : {"scene", "image", "trace_filter", "overrides", "conventions"}) {
      const Json* a = field(rman_, key);
      const Json* b = field(sman_, key);
      if (a && (!b || *a != *b)) {
        why =
            sub_.where("trace.json") + ": its \"" + key +
            "\" differs from the reference's: the traces are not of the same scene with the same options";
        break;
      }
    }
  if (why.empty()) {
    const Json* a = field(field(rman_, "plan"), "full");
    const Json* b = field(field(sman_, "plan"), "full");
    if (!a || !b || *a != *b)
      why = sub_.where("trace.json") +
            " was made with a different --full-plan setting than the reference";
  }
  if (!why.empty()) {
    res_.error = why;
    for (CheckResult& c : res_.checks) fail(c.id.c_str(), why);
    return false;
  }
  const Json* window = field(field(rman_, "trace_filter"), "window");
  if (window && window->is_array()) {
    auto v = [&](int k) { return window->size() == 4 ? as_int(&(*window)[k]).value_or(-1) : -1; };
    complete_ = v(0) <= 0 && v(1) <= 0 && v(2) >= W_ && v(3) >= H_;
  }
  if (const Json* polys = field(field(rman_, "trace_filter"), "polygons");
      polys && polys->is_array())
    complete_ = false;
  return true;
}

}  // namespace pt::grade
