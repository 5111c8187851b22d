#include "scene/json_reader.h"

#include <sstream>
#include <vector>

namespace pt::json {
namespace {

constexpr int kMaxDepth = 64;  // deeper documents are refused before anything recurses

// nlohmann's number-overflow error names no place. A second, SAX pass follows the JSON path
// and stops where the overflow is thrown, so the path is still there to report.
class PathTracker : public nlohmann::json_sax<ojson> {
 public:
  std::string path() const {
    // Appended piece by piece: GCC 12 warns wrongly (-Wrestrict, its bug 105329) on "[" + ... +
    // "]".
    std::string p;
    for (const Level& l : stack_) {
      if (l.array)
        p += '[', p += std::to_string(l.index), p += ']';
      else
        p += p.empty() ? "" : ".", p += l.key;
    }
    return p.empty() ? "(top level)" : p;
  }
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  // Called (not thrown) for the overflow: the path so far is where the number stands.
  bool parse_error(std::size_t, const std::string& token,
                   const nlohmann::detail::exception&) override {
    token_ = token;
    value();  // the overflowing number takes its place in an array
    return false;
  }
  const std::string& token() const { return token_; }

 private:
  struct Level {
    bool array;
    size_t index = 0;
    std::string key;
    bool started = false;
  };
  std::vector<Level> stack_;
  std::string token_;
  bool value() {  // a value arrives: in an array it is the next element
    if (!stack_.empty() && stack_.back().array)
      stack_.back().index += stack_.back().started, stack_.back().started = true;
    return true;
  }
  bool open(bool array) {
    value();
    stack_.push_back(Level{array, 0, {}, false});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
};

std::string overflowing_number(const std::string& text) {
  PathTracker tracker;
  ojson::sax_parse(text, &tracker);
  return tracker.path() + ": the number " + tracker.token() + " ";
}

}  // namespace

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string type_name(const ojson& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "true/false";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

std::string Node::fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

ojson read_json_document(const std::string& text, const std::string& file) {
  ojson j;
  try {
    // The callback sees every value's depth before it is built: refuse deep documents early.
    j = ojson::parse(text, [&](int depth, ojson::parse_event_t, ojson&) {
      if (depth > kMaxDepth)
        throw InputError(file + ": nested more than " + std::to_string(kMaxDepth) +
                         " levels deep; a scene never needs that");
      return true;
    });
  } catch (const ojson::parse_error& e) {
    std::string what = e.what();
    auto at = what.find("parse error");
    throw InputError(file +
                     ": malformed JSON: " + (at == std::string::npos ? what : what.substr(at)));
  } catch (const ojson::out_of_range&) {
    throw InputError(file + ": " + overflowing_number(text) +
                     "is too large for a double; write a smaller one");
  }
  return j;
}

}  // namespace pt::json
