// The scene file's JSON, read as a user wrote it: parsed with a depth limit and every number
// checked, and each value carried with its path (objects[2].transform[0].rotate_y), so that
// every complaint names the file, the place and what was expected. The scene's own rules are
// in load.cpp.
#pragma once
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

#include "scene/scene.h"

namespace pt::json {

// Parses a whole document: malformed JSON, nesting deeper than 64 levels and a number too large
// for a double are refused with an InputError naming `file` (and, for the number, its path).
ojson read_json_document(const std::string& text, const std::string& file);

// The edits (insert, delete, replace) that turn a into b: the typo check's distance.
size_t edit_distance(const std::string& a, const std::string& b);
// "a number", "a string", ...: what a value is, for a message.
std::string type_name(const ojson& j);

// A JSON value with the path that leads to it, so every complaint can say where.
class Node {
 public:
  Node(const ojson& j, std::string path, const std::string& file)
      : j_(j), path_(std::move(path)), file_(file) {}

  const ojson& json() const { return j_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_ + ": " + (path_.empty() ? "(top level)" : path_) + ": " + what);
  }

  Node operator[](const std::string& key) const {
    return Node(j_.at(key), path_.empty() ? key : path_ + "." + key, file_);
  }
  Node at(size_t i) const { return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]", file_); }
  bool has(const std::string& key) const { return j_.contains(key); }

  // Every key must be one we know: a typo is named, never silently ignored.
  void only_keys(std::initializer_list<const char*> allowed) const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      const std::string& k = it.key();
      bool ok = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; });
      if (ok) continue;
      std::string best;
      size_t best_d = 3;
      for (const char* a : allowed)
        if (size_t d = edit_distance(k, a); d < best_d) best_d = d, best = a;
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail("unknown key \"" + k + "\"" + (best.empty() ? "" : " (did you mean \"" + best + "\"?)") +
           "; accepted keys: " + list);
    }
  }

  void expect_object() const {
    if (!j_.is_object()) fail("expected an object { ... }, found " + type_name(j_));
  }
  void expect_array() const {
    if (!j_.is_array()) fail("expected an array [ ... ], found " + type_name(j_));
  }

  double number() const {
    if (!j_.is_number()) fail("expected a number, found " + type_name(j_));
    double v = j_.get<double>();
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  }
  double number_in(double lo, double hi, const std::string& why) const {
    double v = number();
    if (!(v >= lo && v <= hi)) fail("the value " + fmt(v) + " is out of range: " + why);
    return v;
  }
  // An integer, checked for range before conversion (get<int> would truncate or wrap).
  long long integer(long long lo, long long hi) const {
    if (!j_.is_number()) fail("expected a whole number, found " + type_name(j_));
    double v = j_.get<double>();
    if (!std::isfinite(v) || v != std::floor(v))
      fail("expected a whole number, found " + j_.dump());
    if (v < double(lo) || v > double(hi))
      fail("the value " + j_.dump() + " is out of range: expected " + std::to_string(lo) + " to " +
           std::to_string(hi));
    return static_cast<long long>(v);
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("expected true or false, found " + type_name(j_));
    return j_.get<bool>();
  }
  std::string string() const {
    if (!j_.is_string()) fail("expected a string, found " + type_name(j_));
    return j_.get<std::string>();
  }
  dvec3 vec3() const {
    if (!j_.is_array() || j_.size() != 3)
      fail("expected an array of 3 numbers [x, y, z], found " + brief());
    return {at(0).number(), at(1).number(), at(2).number()};
  }
  std::string brief() const {
    std::string s = j_.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
  }
  static std::string fmt(double v);  // as a reader writes it: 0.5, 1e+20

 private:
  const ojson& j_;
  std::string path_;
  const std::string& file_;
};

}  // namespace pt::json
