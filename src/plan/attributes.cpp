#include "plan/attributes.h"

#include <tuple>

namespace pt {
namespace {

template <class F>
void each_slot(const Attributes& a, F&& f) {
  for (auto [name, at, size] : {std::tuple{"I", a.I, 3},
                                {"A", a.A, 3},
                                {"S", a.S, 3},
                                {"N", a.N, 3},
                                {"P", a.P, 3},
                                {"uv", a.uv, 2}})
    if (at >= 0) f(name, at, size);
}

}  // namespace

ojson Attributes::to_json() const {
  ojson slots = ojson::array();
  each_slot(*this, [&](const char* name, int at, int size) {
    slots.push_back({{"name", name}, {"offset", at}, {"size", size}});
  });
  return slots;
}

ojson Attributes::named(const double* v, bool over_w) const {
  ojson j = ojson::object();
  each_slot(*this, [&](const char* name, int at, int size) {
    j[over_w ? std::string(name) + "/w" : std::string(name)] =
        std::vector<double>(v + at, v + at + size);
  });
  if (over_w) j["1/w"] = v[count];
  return j;
}

}  // namespace pt
