// Two traces' JSON compared value by value: the submission's is untrusted (read through
// field/as_int/as_pixel, which never throw on a wrong type), numbers are shown to as many digits
// as make the difference visible, and a Diff names the first key, index and values that differ.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "grade/tolerances.h"

namespace pt::grade {

using Json = ojson;

// ---- Untrusted JSON, read carefully ----

inline const Json* field(const Json* j, const std::string& key) {
  if (!j || !j->is_object()) return nullptr;
  auto it = j->find(key);
  return it == j->end() ? nullptr : &*it;
}

inline std::optional<int64_t> as_int(const Json* j) {
  if (!j || !j->is_number()) return std::nullopt;
  if (j->is_number_unsigned()) {
    const uint64_t u = j->get<uint64_t>();
    return u > uint64_t(INT64_MAX) ? std::nullopt : std::optional<int64_t>(int64_t(u));
  }
  if (j->is_number_integer()) return j->get<int64_t>();
  const double d = j->get<double>();
  if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) return int64_t(d);
  return std::nullopt;
}

// "" if each of `keys` that `record` holds is a whole number, else a type error naming the first
// that is not.
inline std::string not_whole_numbers(const Json& record, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    const Json* v = field(&record, key);
    if (v && !as_int(v))
      return std::string("type error: \"") + key + "\" is " + v->dump().substr(0, 40) + " (JSON " +
             v->type_name() + "), not a whole number";
  }
  return "";
}

inline std::string as_str(const Json* j) {
  return j && j->is_string() ? j->get<std::string>() : std::string();
}

inline std::optional<std::pair<int, int>> as_pixel(const Json* j, int W, int H) {
  if (!j || !j->is_array() || j->size() != 2) return std::nullopt;
  auto i = as_int(&(*j)[0]), k = as_int(&(*j)[1]);
  if (!i || !k || *i < 0 || *k < 0 || *i >= W || *k >= H) return std::nullopt;
  return std::make_pair(int(*i), int(*k));
}

inline const Json& empty_array() {
  static const Json a = Json::array();
  return a;
}
inline const Json& array_or_empty(const Json* j) { return j && j->is_array() ? *j : empty_array(); }

// ---- Showing numbers so that the difference shows ----

inline std::string show(const Json& j, int p) {
  char buf[48];
  if (j.is_number_integer()) return j.dump();
  if (j.is_number_float()) {
    std::snprintf(buf, sizeof buf, "%.*g", p, j.get<double>());
    return buf;
  }
  if (j.is_array()) {
    std::string s = "[";
    for (size_t k = 0; k < j.size() && k < 12; ++k) s += (k ? ", " : "") + show(j[k], p);
    if (j.size() > 12) s += ", ... (" + std::to_string(j.size()) + " in all)";
    return s + "]";
  }
  std::string s = j.dump();
  return s.size() > 120 ? s.substr(0, 117) + "..." : s;
}

inline std::pair<std::string, std::string> show_pair(const Json& a, const Json& b) {
  for (int p = 4; p <= 17; ++p) {
    std::string sa = show(a, p), sb = show(b, p);
    if (sa != sb || p == 17) return {sa, sb};
  }
  return {show(a, 17), show(b, 17)};
}

inline std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// ---- A generic comparison of two JSON values ----

inline bool close(double expected, double got, Tolerance t) {
  if (!std::isfinite(expected) || !std::isfinite(got)) return expected == got;
  return std::fabs(got - expected) <= t.abs + t.rel * std::fabs(expected);
}

inline bool numeric_array(const Json& j) {
  if (!j.is_array()) return false;
  for (const Json& e : j)
    if (!e.is_number()) return false;
  return true;
}

struct Diff {
  std::string path;
  const Json* expected = nullptr;
  const Json* got = nullptr;  // nullptr: missing in the submission
  bool size = false;          // arrays of different lengths
  std::string text() const {
    if (!got)
      return path + ": missing in the submission's record (expected " + show(*expected, 6) + ")";
    if (size)
      return path + ": expected " + std::to_string(expected->size()) + " entries, got " +
             (got->is_array() ? std::to_string(got->size()) : show(*got, 6));
    auto [a, b] = show_pair(*expected, *got);
    return path + ": expected " + a + ", got " + b;
  }
};

inline bool differ(const Json& a, const Json& b, const std::string& key, TolFn tol,
                   const std::string& path, Diff& d, int depth = 0) {
  auto report = [&](bool size) {
    d = {path, &a, &b, size};
    return true;
  };
  if (depth > 64) return report(false);
  if (a.is_number()) {
    if (!b.is_number()) return report(false);
    return close(a.get<double>(), b.get<double>(), tol(key)) ? false : report(false);
  }
  if (numeric_array(a) && !a.empty()) {
    if (!b.is_array()) return report(false);
    if (b.size() != a.size()) return report(true);
    for (size_t k = 0; k < a.size(); ++k)
      if (!b[k].is_number() || !close(a[k].get<double>(), b[k].get<double>(), tol(key)))
        return report(false);
    return false;
  }
  if (a.is_array()) {
    if (!b.is_array()) return report(false);
    if (b.size() != a.size()) return report(true);
    for (size_t k = 0; k < a.size(); ++k)
      if (differ(a[k], b[k], key, tol, path + "[" + std::to_string(k) + "]", d, depth + 1))
        return true;
    return false;
  }
  if (a.is_object()) {
    if (!b.is_object()) return report(false);
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (kProse.count(it.key())) continue;
      const std::string sub = path.empty() ? it.key() : path + "." + it.key();
      auto jt = b.find(it.key());
      if (jt == b.end()) {
        d = {sub, &it.value(), nullptr, false};
        return true;
      }
      if (differ(it.value(), *jt, it.key(), tol, sub, d, depth + 1)) return true;
    }
    return false;
  }
  return a == b ? false : report(false);
}

// The first of `keys` that differs between two records (a key missing from both is fine).
inline bool differ_in(const Json& a, const Json& b, std::initializer_list<const char*> keys,
                      TolFn tol, Diff& d) {
  for (const char* k : keys) {
    const Json* x = field(&a, k);
    const Json* y = field(&b, k);
    if (!x && !y) continue;
    if (!x) {
      static const Json none;  // the reference has no such field: the submission's is extra
      d = {k, &none, y, false};
      return true;
    }
    if (!y) {
      d = {k, x, nullptr, false};
      return true;
    }
    if (differ(*x, *y, k, tol, k, d)) return true;
  }
  return false;
}

// Does b hold the corners of a, perhaps starting at another corner? The rotation r with
// b[(k + r) % n] ~ a[k], or -1 (sizes differ: -2).
inline int rotation(const Json& a, const Json& b,
                    const std::function<bool(const Json&, const Json&)>& same) {
  if (!a.is_array() || !b.is_array() || a.size() != b.size()) return -2;
  const size_t n = a.size();
  if (n == 0) return 0;
  for (size_t r = 0; r < n; ++r) {
    bool all = true;
    for (size_t k = 0; k < n && all; ++k) all = same(a[k], b[(k + r) % n]);
    if (all) return int(r);
  }
  return -1;
}

inline bool same_geom(const Json& x, const Json& y) {
  Diff d;
  return !differ(
      x, y, "", [](const std::string&) { return in_force(kGeomId); }, "", d);
}
inline bool same_exact(const Json& x, const Json& y) {
  Diff d;
  return !differ(
      x, y, "", [](const std::string&) { return kExact; }, "", d);
}

// Why two polygons (lists of corners) are not the same polygon, or "".
inline std::string polygon_difference(const Json& a, const Json& b, bool exact) {
  auto same = exact ? same_exact : same_geom;
  const int r = rotation(a, b, same);
  if (r >= 0) return "";
  if (!b.is_array()) return "expected a list of corners, got " + show(b, 6);
  if (r == -2)
    return "expected " + std::to_string(a.size()) + " corners, got " + std::to_string(b.size());
  // Align on the first corner if it is anywhere, and show the first corner that is not there.
  size_t start = 0;
  for (size_t k = 0; k < b.size(); ++k)
    if (same(a[0], b[k])) start = k;
  for (size_t k = 0; k < a.size(); ++k) {
    const Json& got = b[(k + start) % b.size()];
    if (!same(a[k], got)) {
      auto [x, y] = show_pair(a[k], got);
      return "corner " + std::to_string(k) + ": expected " + x + ", got " + y;
    }
  }
  return "the corners differ";
}

using Index = std::map<int64_t, const Json*>;
inline Index by_polygon(const Json& records) {
  Index ix;
  for (const Json& r : array_or_empty(&records))
    if (auto p = as_int(field(&r, "polygon"))) ix.emplace(*p, &r);
  return ix;
}

// Pixel sets of intervals, for MISSING and EXTRA.
inline std::string interval_text(int64_t a, int64_t b, const char* what) {
  return a == b ? "pixel " + std::to_string(a) + " " + what
                : "pixels " + std::to_string(a) + " to " + std::to_string(b) + " " + what;
}
// [a0, a1] minus [b0, b1]: up to two intervals.
inline std::vector<std::pair<int64_t, int64_t>> minus(int64_t a0, int64_t a1, int64_t b0,
                                                      int64_t b1) {
  std::vector<std::pair<int64_t, int64_t>> out;
  if (a0 > a1) return out;
  if (b0 > b1 || b1 < a0 || b0 > a1) return {{a0, a1}};
  if (a0 < b0) out.push_back({a0, b0 - 1});
  if (b1 < a1) out.push_back({b1 + 1, a1});
  return out;
}

}  // namespace pt::grade
