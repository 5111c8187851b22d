// A list of indices that holds its own values or views another list's. A stage whose output has
// the same polygons as its input (the screen stage's are the clipper's; the clipper's are the
// world's when it passes every polygon whole) views the input's lists instead of copying them,
// and the caller keeps the input beside the output, as run_pipeline keeps every stage's output
// in one RunResult. Writing to a view first makes it a list of its own; a copy of a view is a
// list of its own too, so that a copied output never refers into the one it was copied from.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

namespace pt {

class IndexList {
 public:
  IndexList() = default;
  IndexList(std::initializer_list<uint32_t> values) : own_(values) { sync(); }
  IndexList(const IndexList& o) : own_(o.begin(), o.end()) { sync(); }
  IndexList& operator=(const IndexList& o) {
    if (this != &o) own_.assign(o.begin(), o.end()), sync();
    return *this;
  }
  // A moved vector keeps its buffer, so views into it stay good; the list moved from is empty.
  IndexList(IndexList&& o) noexcept : own_(std::move(o.own_)), values_(o.values_) { o.reset(); }
  IndexList& operator=(IndexList&& o) noexcept {
    if (this != &o) own_ = std::move(o.own_), values_ = o.values_, o.reset();
    return *this;
  }
  IndexList& operator=(std::initializer_list<uint32_t> values) {
    own_.assign(values), sync();
    return *this;
  }

  // Refers to `values` (kept alive by the caller) until the next write or clear.
  void view(std::span<const uint32_t> values) { own_.clear(), values_ = values; }
  bool viewing() const { return !values_.empty() && values_.data() != own_.data(); }

  size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  const uint32_t* data() const { return values_.data(); }
  const uint32_t* begin() const { return values_.data(); }
  const uint32_t* end() const { return values_.data() + values_.size(); }
  uint32_t operator[](size_t i) const { return values_[i]; }
  uint32_t back() const { return values_.back(); }
  operator std::span<const uint32_t>() const { return values_; }
  bool operator==(const IndexList& o) const { return std::ranges::equal(values_, o.values_); }

  // Writes: a view becomes a list of its own first. clear() keeps the buffer (types.h says why).
  void clear() { own_.clear(), sync(); }
  void assign(size_t n, uint32_t value) { own_.assign(n, value), sync(); }
  void reserve(size_t n) { owned().reserve(n), sync(); }
  void push_back(uint32_t value) { owned().push_back(value), sync(); }
  void append(std::span<const uint32_t> values) {
    owned().insert(own_.end(), values.begin(), values.end()), sync();
  }

 private:
  std::vector<uint32_t>& owned() {
    if (viewing()) own_.assign(values_.begin(), values_.end());
    return own_;
  }
  void sync() { values_ = own_; }
  void reset() { own_.clear(), sync(); }

  std::vector<uint32_t> own_;
  std::span<const uint32_t> values_;  // own_, or the list viewed
};

}  // namespace pt
