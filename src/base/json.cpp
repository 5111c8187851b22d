#include "base/json.h"

namespace pt {

ojson rows(const dmat4& m) {
  ojson r = ojson::array();
  for (int i = 0; i < 4; ++i) r.push_back({m[0][i], m[1][i], m[2][i], m[3][i]});
  return r;
}
ojson rows(const dmat3& m) {
  ojson r = ojson::array();
  for (int i = 0; i < 3; ++i) r.push_back({m[0][i], m[1][i], m[2][i]});
  return r;
}
ojson arr(const dvec3& v) { return {v.x, v.y, v.z}; }
ojson arr(const dvec4& v) { return {v.x, v.y, v.z, v.w}; }

}  // namespace pt
